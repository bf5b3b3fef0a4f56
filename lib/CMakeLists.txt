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
# float128 (extended_precision.hpp): the double engine's fallback on stiff points.
target_link_libraries(enrich_lib PUBLIC quadmath)
# Conditioning audit of M(x) (`enrich audit`).
target_sources(enrich_lib PRIVATE audit/audit_points.cpp audit/refinement.cpp audit/gram_figures.cpp
  audit/scene_audit.cpp audit/audit_report.cpp audit/audit_plots.cpp)
