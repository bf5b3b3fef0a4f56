add_library(enrich_lib STATIC
  scalar.cpp
  engine_spec.cpp
  scene.cpp
  lemmas.cpp
  runner.cpp
  report.cpp
  eval_json.cpp
  checks/check_result.cpp)
target_include_directories(enrich_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(enrich_lib PUBLIC
  Eigen3::Eigen Boost::headers PkgConfig::MPFR PkgConfig::GMP
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
set_target_properties(enrich_lib PROPERTIES OUTPUT_NAME enrich)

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
