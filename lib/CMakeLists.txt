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
  converge/target.cpp converge/regime.cpp converge/refine.cpp converge/settings.cpp
  converge/fit.cpp converge/sweep.cpp converge/sweep_report.cpp converge/gnuplot.cpp converge/plot.cpp
  converge/engine_cost.cpp converge/discretisation_cost.cpp)
target_link_libraries(enrich_lib PUBLIC ${ENRICH_MUPARSER})
# Batched double path (issue 7): lib/fast/.
target_sources(enrich_lib PRIVATE fast/batch_evaluator.cpp)
