#include "checks/run_table.hpp"

#include "output/figure_text.hpp"

#include <algorithm>
#include <iomanip>
#include <optional>
#include <sstream>

namespace enrich {

void print_table(std::ostream& os, const SceneReport& report) {
  os << "scene " << report.scene << "\n";
  if (report.checks_by_default)
    os << "  note: the scene lists no checks.run: running every check its sample allows\n";
  // The check column fits the longest name (13 for the paper's checks).
  int width = 13;
  for (const auto& r : report.results) width = std::max(width, static_cast<int>(r.check.size()) + 1);
  os << std::left << "  " << std::setw(width) << "check" << std::setw(12) << "engine" << std::setw(8)
     << "status" << std::right << std::setw(7) << "points" << std::setw(8) << "values" << "  "
     << std::left << std::setw(14) << "worst x" << std::setw(20) << "at" << std::right
     << std::setw(10) << "|resid|" << std::setw(10) << "/allow" << std::setw(10) << "sharp"
     << std::setw(10) << "fwd(eps)" << "  note\n";
  for (const auto& r : report.results) {
    os << "  " << std::left << std::setw(width) << r.check << std::setw(12) << r.engine << std::setw(8)
       << to_string(r.status) << std::right << std::setw(7) << r.points << std::setw(8) << r.values
       << "  " << std::left << std::setw(14) << r.worst_x.substr(0, 13) << std::setw(20)
       << r.worst_at.substr(0, 19) << std::right << std::setw(10) << figure_text(r.residual)
       << std::setw(10) << figure_text(r.allowance_ratio) << std::setw(10) << figure_text(r.sharpness)
       << std::setw(10) << figure_text(r.forward_error_eps) << "  " << r.note << "\n";
  }
}

void RunSummary::add(const SceneReport& r) {
  ++scenes;
  for (const auto& c : r.results) {
    if (c.status == CheckStatus::pass) ++pass;
    if (c.status == CheckStatus::fail) ++fail;
    if (c.status == CheckStatus::not_applicable) ++not_applicable;
    if (c.status == CheckStatus::partial) ++partial;
  }
}

std::string RunSummary::line() const {
  return std::to_string(scenes) + " scene(s), " + std::to_string(pass + fail + not_applicable + partial) +
         " check result(s): " + std::to_string(pass) + " pass, " + std::to_string(fail) + " fail, " +
         std::to_string(not_applicable) + " n/a" + (partial ? ", " + std::to_string(partial) + " partial" : "");
}

}  // namespace enrich
