add_executable(enrich main.cpp run.cpp eval.cpp audit.cpp)
target_include_directories(enrich PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(enrich PRIVATE enrich_lib CLI11::CLI11)
