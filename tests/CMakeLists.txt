# enrich_test(name): tests/name.cpp as a doctest executable registered with ctest.
if(NOT COMMAND enrich_test)
  function(enrich_test name)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE enrich_lib doctest::doctest)
    target_compile_definitions(${name} PRIVATE DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
                                                ENRICH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME ${name} COMMAND ${name})
  endfunction()
endif()
enrich_test(test_converge)
