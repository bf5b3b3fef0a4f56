#include "checks/check_result.hpp"

namespace enrich {

std::string to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::pass: return "pass";
    case CheckStatus::fail: return "fail";
    case CheckStatus::not_applicable: return "n/a";
    case CheckStatus::partial: return "partial";
  }
  return "?";
}

nlohmann::json CheckResult::to_json() const {
  nlohmann::json j{{"check", check},   {"engine", engine},     {"status", to_string(status)},
                   {"points", points}, {"values", values},     {"worst_x", worst_x},
                   {"worst_at", worst_at}, {"residual", residual}};
  j["allowance_ratio"] = allowance_ratio ? nlohmann::json(*allowance_ratio) : nlohmann::json();
  j["sharpness"] = sharpness ? nlohmann::json(*sharpness) : nlohmann::json();
  j["sharpness_at"] = sharpness_at;
  j["forward_error_eps"] = forward_error_eps ? nlohmann::json(*forward_error_eps) : nlohmann::json();
  j["note"] = note;
  j["details"] = details;
  return j;
}

}  // namespace enrich
