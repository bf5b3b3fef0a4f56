add_executable(enrich main.cpp run.cpp eval.cpp plot.cpp)
target_sources(enrich PRIVATE converge.cpp converge_engines.cpp converge_cost.cpp)
target_sources(enrich PRIVATE audit.cpp)
target_include_directories(enrich PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(enrich PRIVATE enrich_lib CLI11::CLI11)
target_sources(enrich PRIVATE golden.cpp)
target_sources(enrich PRIVATE solve.cpp)
target_link_libraries(enrich PRIVATE enrich_solve)
target_sources(enrich PRIVATE prove.cpp)
target_link_libraries(enrich PRIVATE enrich_prove)

# Benchmarks (issue 7): build/bin/enrich-bench, Google Benchmark (libbenchmark-dev).
find_package(benchmark QUIET)
enrich_require(benchmark_FOUND libbenchmark-dev "Google Benchmark (enrich-bench)")
add_executable(enrich-bench bench/bench_main.cpp)
target_include_directories(enrich-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(enrich-bench PRIVATE enrich_lib CLI11::CLI11 benchmark::benchmark)

# `cmake --install` puts the command beside the package (lib/CMakeLists.txt).
install(TARGETS enrich RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
