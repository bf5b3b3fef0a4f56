
# enrich_test(name): a doctest suite tests/name.cpp registered with ctest
# (defined here unless the project already has it).
if(NOT COMMAND enrich_test)
  function(enrich_test name)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE enrich_lib doctest::doctest ${ARGN})
    target_compile_definitions(${name} PRIVATE ENRICH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endfunction()
endif()
enrich_test(solve_shape_fast enrich_solve)
enrich_test(solve_convergence enrich_solve)
target_compile_definitions(solve_shape_fast PRIVATE ENRICH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(solve_convergence PRIVATE ENRICH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
