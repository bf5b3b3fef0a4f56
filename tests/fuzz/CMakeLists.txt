# libFuzzer targets (issue 8): configure with CXX=clang++ -DENRICH_FUZZ=ON;
# .ci/fuzz runs them briefly on tests/fuzz/corpus/.
foreach(target scene eval)
  add_executable(fuzz_${target} fuzz_${target}.cpp harness.cpp)
  target_link_libraries(fuzz_${target} PRIVATE enrich_lib)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
