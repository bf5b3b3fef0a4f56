include(doctest)

# enrich_tests builds every doctest executable (.ci/sanitize runs them all);
# tests/doctest_executables.txt lists their names, one a line.
add_custom_target(enrich_tests)
file(WRITE ${PROJECT_BINARY_DIR}/tests/doctest_executables.txt "")

# enrich_test(name [libs...]): tests/name.cpp as one doctest executable,
# linked with enrich_lib and the extra libraries; every TEST_CASE becomes a ctest test.
function(enrich_test name)
  add_executable(${name} ${name}.cpp)
  add_dependencies(enrich_tests ${name})
  file(APPEND ${PROJECT_BINARY_DIR}/tests/doctest_executables.txt "${name}\n")
  target_link_libraries(${name} PRIVATE enrich_lib doctest::doctest ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ENRICH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  doctest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         PROPERTIES ENVIRONMENT "ENRICH=$<TARGET_FILE:enrich>")
endfunction()

enrich_test(test_scalar)
enrich_test(test_window)
enrich_test(test_window_kernel)
enrich_test(test_diffuse)
enrich_test(test_cloud)
enrich_test(test_dilations)
enrich_test(test_target_support)
enrich_test(test_lagrange)
enrich_test(test_right_hand_side)
enrich_test(test_particles)
enrich_test(test_lemmas)
enrich_test(test_enrichment_properties)
enrich_test(test_independent_exact)
enrich_test(test_scene)
enrich_test(test_cli)

# The default scene suite must pass in every engine it lists (exact and
# double among them).
file(GLOB default_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/scenes/*.toml)
add_test(NAME default_scene_suite COMMAND enrich run ${default_scenes})
# The point clouds through `run` (exit 0: every check passes or is n/a, never a failure).
file(GLOB cloud_scenes ${PROJECT_SOURCE_DIR}/data/scenes/cloud/*.toml)
add_test(NAME cloud_scene_suite COMMAND enrich run ${cloud_scenes})

# Golden values (issue 6). golden_other_code stands for another EFG code: it
# shares no source with enrich and writes a CSV for `enrich golden compare`.
enrich_test(test_golden)
add_executable(golden_other_code golden_other_code.cpp)
target_link_libraries(golden_other_code PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_golden PRIVATE GOLDEN_OTHER_CODE="$<TARGET_FILE:golden_other_code>")
add_dependencies(test_golden golden_other_code enrich)
foreach(engine double mpfr:128 exact)
  string(REPLACE ":" "" tag ${engine})
  add_test(NAME golden_check_${tag} COMMAND enrich golden check --engine ${engine}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# The committed deterministic reports of data/reports/ are what their commands
# print now (data/README.md, "Reports").
# (The audit table and the exact-twin solve take minutes: .ci/run checks them in a stage of its own.)
add_test(NAME reports_current COMMAND bash ${PROJECT_SOURCE_DIR}/data/reports/regenerate --check
         suite golden solve converge)
set_tests_properties(reports_current PROPERTIES ENVIRONMENT "ENRICH=$<TARGET_FILE:enrich>")

# The README's tutorial gives the results it shows (python3, jq: .ci/setup).
add_test(NAME readme_tutorial COMMAND ${ENRICH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/tutorial/check_readme.py
         ${PROJECT_SOURCE_DIR}/README.md WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# A python3 without numpy comes first on PATH, as on many users' machines: the
# README's Python commands must work as written (build/bin/enrich-python).
set_tests_properties(readme_tutorial PROPERTIES ENVIRONMENT "ENRICH=$<TARGET_FILE:enrich>"
  ENVIRONMENT_MODIFICATION "PATH=path_list_prepend:${CMAKE_CURRENT_SOURCE_DIR}/tutorial/python_without_numpy")
# ... and that interpreter, importing the module, is told which one it is for.
add_test(NAME python_import_elsewhere COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/import_elsewhere.sh
         ${CMAKE_CURRENT_SOURCE_DIR}/tutorial/python_without_numpy/python3 ${ENRICH_PYTHON_DIR} ${ENRICH_PYTHON})

# A second implementation that shares no code with lib/ (tests/reference/shapes.py,
# rationals and Taylor jets in plain Python): eval in the exact engine equal to it
# string for string, double within a first-order bound, the audit's figures to one
# ulp, on every shipped scene the tool reads (tests/README.md, "Reference data").
add_test(NAME reference_shapes COMMAND ${ENRICH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/reference/check_shapes.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reference_shapes PROPERTIES ENVIRONMENT "ENRICH=$<TARGET_FILE:enrich>" TIMEOUT 300)
# Point clouds: every value of `eval --engine exact` on data/scenes/cloud against
# tests/reference/clouds.py's own MLS in the global monomials (no code shared).
add_test(NAME reference_clouds COMMAND ${ENRICH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/reference/clouds.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reference_clouds PROPERTIES ENVIRONMENT "ENRICH=$<TARGET_FILE:enrich>" TIMEOUT 300)
# The point clouds' golden files from their problem blocks alone, and `golden compare` of that CSV.
add_test(NAME reference_cloud_golden COMMAND ${ENRICH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/reference/clouds.py --golden
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reference_cloud_golden PROPERTIES ENVIRONMENT "ENRICH=$<TARGET_FILE:enrich>" TIMEOUT 300)

# Convergence studies (issue 4).
enrich_test(test_converge)
target_compile_definitions(test_converge PRIVATE DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN)

# Conditioning audit and the stiff catalogue (issue 3).
enrich_test(test_audit)
enrich_test(test_stiff_catalog)
# Its own copy of the evaluation chain, like test_core_guards, for the mutation harness.
target_compile_definitions(test_stiff_catalog PRIVATE ENRICH_EVALUATE_EVERYWHERE)

# Enriched Galerkin solve (issue 5).
enrich_test(solve_shape_values enrich_solve)
enrich_test(solve_convergence enrich_solve)
enrich_test(solve_quadrature enrich_solve)
enrich_test(solve_nullity enrich_solve)
enrich_test(solve_orders enrich_solve)
enrich_test(solve_particle_basis enrich_solve)

# Reliability (issue 8): fuzz corpus and findings replayed in every build,
# the SIGKILL, determinism, golden --update and size-limit tests.
enrich_test(test_fuzz_replay)
target_sources(test_fuzz_replay PRIVATE fuzz/harness.cpp)
enrich_test(test_reliability)

# The figures the docs state about the default suite (issue 11).
enrich_test(test_suite_figures)

# Batched double path (issue 7), and a smoke run of the benchmark (< 10 s).
enrich_test(test_fast_batch)
# The point evaluator: update flags, precision policy, GramSolver; its own copy
# of the evaluator (no extern templates), so that a mutant of core/evaluator.hpp
# reaches it by recompiling this file alone.
enrich_test(test_evaluator)
target_compile_definitions(test_evaluator PRIVATE ENRICH_EVALUATE_EVERYWHERE)
add_test(NAME bench_smoke COMMAND enrich-bench --smoke)

# CI stops at the first failing stage (issue 11): .ci/run against stand-ins.
add_test(NAME ci_run_stops_on_failure COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ci/run_stops_on_failure.sh)
add_test(NAME ci_regenerate_fails_on_failed_check COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ci/regenerate_fails_on_failed_check.sh)

# Guards of the numeric core for the mutation harness (issue 11, tests/mutation/):
# doctest's main in its own object, the solve's guard in its own executable,
# so that a mutation recompiles only the file that instantiates it.
enrich_test(test_core_guards)
target_sources(test_core_guards PRIVATE guards_main.cpp)
# Its own copy of the evaluation chain (no extern templates, core/evaluator.hpp):
# a mutation of a header of the chain then reaches it by recompiling this file.
target_compile_definitions(test_core_guards PRIVATE ENRICH_EVALUATE_EVERYWHERE)
enrich_test(test_solve_guards enrich_solve)
target_sources(test_solve_guards PRIVATE guards_main.cpp)
enrich_test(test_allowance_guards)
target_sources(test_allowance_guards PRIVATE guards_main.cpp)

# The mutation list still applies to the sources (each original text found
# exactly once): a refactor that rots it fails here, not silently in a
# later harness run. CI runs a subset of the mutants (.ci/run, stage mutation);
# the full list is run by hand (tests/mutation/RESULTS.md).
add_test(NAME mutation_list_applies COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mutation/run --list)
# ... and CI's subset (tests/mutation/ci.txt) still names a mutant in every folder of lib/.
# The layers of lib/ (lib/README.md): no include runs up a layer or between studies.
add_test(NAME layout_layers COMMAND ${ENRICH_PYTHON} ${PROJECT_SOURCE_DIR}/tests/layout/layers.py)
add_test(NAME layout_layers_refuse COMMAND bash ${PROJECT_SOURCE_DIR}/tests/layout/layers_refuse.sh ${ENRICH_PYTHON})
add_test(NAME mutation_ci_subset_covers_lib COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mutation/run --ci --list)

# `enrich prove` (issue 14): the certified polynomial layer and the claims.
enrich_test(prove_polynomials enrich_prove)
enrich_test(prove_claims enrich_prove)
enrich_test(prove_cloud_regularity enrich_prove)

# The installed package (issue 15): `cmake --install` into a fresh prefix, a
# separate project (tests/downstream/) found through find_package(enrich),
# one exact evaluation whose partition of unity must be 1 exactly.
add_test(NAME downstream_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run ${PROJECT_BINARY_DIR}
                 ${PROJECT_BINARY_DIR}/downstream)

# Plain MLS scenes (issue 15, [enrichment] mode = "mls"): the consistency
# check (reproduction of degree ≤ m with its derivatives) in every engine.
# A Gaussian's scenes run without the exact engine, which cannot evaluate it.
file(GLOB mls_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/scenes/golden/mls_*.toml)
set(mls_gaussian_scenes ${mls_scenes})
list(FILTER mls_scenes EXCLUDE REGEX "gaussian")
list(FILTER mls_gaussian_scenes INCLUDE REGEX "gaussian")
add_test(NAME mls_scene_suite COMMAND enrich run ${mls_scenes} --engines double,long-double,exact,mpfr:128)
add_test(NAME mls_gaussian_scene_suite COMMAND enrich run ${mls_gaussian_scenes} --engines double,long-double,mpfr:128)

# The Python module (issue 15): tests/python/ under pytest, and the two
# example scripts of lib/python/examples/ run as a user would.
add_test(NAME python_module
         COMMAND ${ENRICH_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_module PROPERTIES ENVIRONMENT
  "PYTHONPATH=${ENRICH_PYTHON_DIR};ENRICH=$<TARGET_FILE:enrich>;GOLDEN_OTHER_CODE=$<TARGET_FILE:golden_other_code>")
add_test(NAME python_example_plot_shapes
         COMMAND ${ENRICH_PYTHON} lib/python/examples/plot_shapes.py data/scenes/golden/mls_m2_quartic_nonuniform.toml
                 ${PROJECT_BINARY_DIR}/python/mls_m2_shapes.png --points 401
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME python_example_convergence
         COMMAND ${ENRICH_PYTHON} lib/python/examples/convergence.py data/scenes/converge/both.toml --levels 3
                 --plot ${PROJECT_BINARY_DIR}/python/both_errors.png
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_example_plot_shapes python_example_convergence PROPERTIES
  ENVIRONMENT "PYTHONPATH=${ENRICH_PYTHON_DIR};MPLCONFIGDIR=${PROJECT_BINARY_DIR}/python/mpl")
# The overhead benchmark's start-up (its figures: data/reports/perf/python.md).
add_test(NAME python_overhead_smoke
         COMMAND ${ENRICH_PYTHON} verify/bench/python_overhead.py --points 2000 --repeats 1
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_overhead_smoke PROPERTIES ENVIRONMENT "PYTHONPATH=${ENRICH_PYTHON_DIR}")
