add_library(enrich_lib STATIC
  core/evaluator_double.cpp
  core/evaluator_long_double.cpp
  core/evaluator_mpfr.cpp
  core/evaluator_rational.cpp
  arith/scalar.cpp
  arith/engine_spec.cpp
  scene/refinement.cpp scene/gram_regularity.cpp
  scene/scene.cpp
  scene/toml_reader.cpp
  scene/window_reader.cpp scene/cloud_scene.cpp
  core/lemmas.cpp
  core/cloud_degeneracy.cpp
  checks/runner.cpp checks/cloud_run.cpp
  output/atomic_write.cpp
  checks/run_table.cpp
  output/gnuplot_runner.cpp
  eval/eval_json.cpp
  eval/shape_plot.cpp
  eval/cloud_json.cpp eval/cloud_plot.cpp
  checks/check_result.cpp)
# Headers include each other from lib/'s root ("core/phases.hpp"); installed,
# they sit under include/enrich/, which is on an installed user's path too.
include(GNUInstallDirs)
target_include_directories(enrich_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/enrich>)
target_link_libraries(enrich_lib PUBLIC
  Eigen3::Eigen Boost::headers PkgConfig::MPFR PkgConfig::GMP
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json nanoflann::nanoflann)
set_target_properties(enrich_lib PROPERTIES OUTPUT_NAME enrich)
# Position-independent, so that the Python module (a shared object) can link
# the static library; without semantic interposition GCC inlines and
# optimises the library's own calls as before.
set_target_properties(enrich_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(enrich_lib PRIVATE -fno-semantic-interposition)
endif()
# Golden values (issue 6); golden/sha256.cpp hashes scene bytes through
# OpenSSL's EVP API (Debian package libssl-dev).
target_sources(enrich_lib PRIVATE golden/sha256.cpp golden/golden_file.cpp golden/generate.cpp
                                  golden/ulps.cpp golden/check.cpp)
find_package(OpenSSL QUIET COMPONENTS Crypto)
enrich_require(OpenSSL_FOUND libssl-dev "OpenSSL (SHA-256 for golden-file provenance)")
target_link_libraries(enrich_lib PUBLIC OpenSSL::Crypto)

# Convergence studies (Remark 3.3) and error against run time: lib/converge/.
find_library(ENRICH_MUPARSER muparser)
enrich_require(ENRICH_MUPARSER libmuparser-dev "muparser (user-given target expressions)")
target_sources(enrich_lib PRIVATE
  model/window.cpp model/cloud_window.cpp model/target.cpp converge/target.cpp converge/regime.cpp converge/refine.cpp converge/settings.cpp
  converge/fit.cpp converge/sweep.cpp converge/sweep_report.cpp converge/gnuplot.cpp converge/plot.cpp
  converge/engine_cost.cpp converge/discretisation_cost.cpp)
target_link_libraries(enrich_lib PUBLIC ${ENRICH_MUPARSER})

# Conditioning audit (issue 3): lib/audit/; float128 (arith/extended_precision.hpp)
# is the double engine's fallback on stiff points, through GCC's libquadmath.
target_link_libraries(enrich_lib PUBLIC quadmath)
# Clang (the sanitizer and fuzz builds) links libquadmath but does not see
# GCC's quadmath.h; expose that one header alone (GCC's whole include
# directory would shadow clang's own intrinsics headers).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  file(GLOB quadmath_headers /usr/lib/gcc/${CMAKE_LIBRARY_ARCHITECTURE}/*/include/quadmath.h)
  list(SORT quadmath_headers COMPARE NATURAL ORDER DESCENDING)
  list(GET quadmath_headers 0 quadmath_header)
  configure_file(${quadmath_header} ${CMAKE_BINARY_DIR}/quadmath-include/quadmath.h COPYONLY)
  target_include_directories(enrich_lib SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/quadmath-include>)
endif()
# Conditioning audit of M(x) (`enrich audit`).
target_sources(enrich_lib PRIVATE audit/audit_points.cpp audit/gram_figures.cpp
  audit/scene_audit.cpp audit/audit_report.cpp audit/audit_plots.cpp audit/cloud_audit.cpp)


# The enriched Galerkin solve (lib/solve/): SuiteSparse 5.12 on Debian ships
# no CMake or pkg-config files, so its headers and libraries are found by name
# (DEPENDENCY-NOTES.md).
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
foreach(lib cholmod umfpack spqr amd colamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib})
  if(NOT SUITESPARSE_${lib}_LIBRARY)
    set(SUITESPARSE_INCLUDE_DIR SUITESPARSE_INCLUDE_DIR-NOTFOUND)
  endif()
endforeach()
enrich_require(SUITESPARSE_INCLUDE_DIR libsuitesparse-dev "SuiteSparse (CHOLMOD, UMFPACK, SPQR)")
add_library(enrich_solve STATIC
  solve/solve_spec.cpp
  solve/enriched_space.cpp
  solve/nullity.cpp
  solve/linear_solve.cpp
  solve/solve_run.cpp
  solve/solve_output.cpp)
target_include_directories(enrich_solve PUBLIC ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(enrich_solve PUBLIC enrich_lib
  ${SUITESPARSE_spqr_LIBRARY} ${SUITESPARSE_umfpack_LIBRARY} ${SUITESPARSE_cholmod_LIBRARY}
  ${SUITESPARSE_amd_LIBRARY} ${SUITESPARSE_colamd_LIBRARY} ${SUITESPARSE_suitesparseconfig_LIBRARY})

# Batched path and fast twins (issue 7): lib/core/.
target_sources(enrich_lib PRIVATE core/batch_evaluator.cpp core/batch_twins.cpp)

# Proofs on the whole domain (`enrich prove`): lib/prove/. FLINT 2.9 and Arb
# 2.23 (Debian libflint-dev, libflint-arb-dev) ship no CMake or pkg-config
# files: headers and libraries are found by name (DEPENDENCY-NOTES.md).
find_path(ENRICH_ARB_INCLUDE_DIR arb.h)
find_path(ENRICH_FLINT_INCLUDE_DIR flint/fmpq_poly.h)
find_library(ENRICH_ARB_LIBRARY flint-arb)
find_library(ENRICH_FLINT_LIBRARY flint)
if(NOT ENRICH_ARB_LIBRARY OR NOT ENRICH_FLINT_LIBRARY)
  set(ENRICH_ARB_INCLUDE_DIR ENRICH_ARB_INCLUDE_DIR-NOTFOUND)
endif()
enrich_require(ENRICH_ARB_INCLUDE_DIR libflint-arb-dev "Arb (ball arithmetic and root isolation for enrich prove)")
enrich_require(ENRICH_FLINT_INCLUDE_DIR libflint-dev "FLINT (exact polynomials for enrich prove)")
add_library(enrich_prove STATIC prove/exact_poly.cpp prove/inverse_norm.cpp prove/prove_scene.cpp prove/prove_report.cpp
            prove/cloud_regularity.cpp prove/cloud_radial.cpp)
target_include_directories(enrich_prove PUBLIC ${ENRICH_ARB_INCLUDE_DIR} ${ENRICH_FLINT_INCLUDE_DIR})
target_link_libraries(enrich_prove PUBLIC enrich_lib ${ENRICH_ARB_LIBRARY} ${ENRICH_FLINT_LIBRARY})

# The Python module (issue 15): lib/python/.
add_subdirectory(python)

# The installed package (issue 15): `cmake --install build --prefix P` puts the
# headers under P/include/enrich/, the static libraries under P/lib/ and the
# package config under P/lib/cmake/enrich/, so that another project writes
# find_package(enrich) and links enrich::enrich (evaluation, checks, golden,
# converge, audit), enrich::solve (the Galerkin solve) or enrich::prove.
# The config finds the same Debian packages again (cmake/enrichConfig.cmake.in);
# tests/downstream/ is such a project, built against an installed copy by ctest.
set_target_properties(enrich_solve PROPERTIES OUTPUT_NAME enrich_solve EXPORT_NAME solve)
set_target_properties(enrich_prove PROPERTIES OUTPUT_NAME enrich_prove EXPORT_NAME prove)
set_target_properties(enrich_lib PROPERTIES EXPORT_NAME enrich)
install(TARGETS enrich_lib enrich_solve enrich_prove EXPORT enrichTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/enrich
        FILES_MATCHING PATTERN "*.hpp" PATTERN "python" EXCLUDE)
set(ENRICH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/enrich)
install(EXPORT enrichTargets NAMESPACE enrich:: DESTINATION ${ENRICH_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/enrichConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/enrichConfig.cmake
                              INSTALL_DESTINATION ${ENRICH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/enrichConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/enrichConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/enrichConfigVersion.cmake
        DESTINATION ${ENRICH_CMAKE_DIR})
