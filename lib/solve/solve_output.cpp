#include "solve/solve_output.hpp"

#include "output/atomic_write.hpp"
#include "output/gnuplot_runner.hpp"

#include <filesystem>
#include <iomanip>
#include <sstream>

namespace enrich::solve {

using nlohmann::json;

namespace {
std::string num(const json& j, int precision = 3, bool fixed = false) {
  if (j.is_null()) return "-";
  if (j.is_number_integer()) return std::to_string(j.get<long>());
  std::ostringstream os;
  if (fixed) os << std::fixed;
  else os << std::scientific;
  os << std::setprecision(precision) << j.get<double>();
  return os.str();
}
json at(const json& j, const std::string& key) { return j.contains(key) ? j[key] : json(); }
// The nullity: exact, or structural ("s"), unverified without SuiteSparseQR ("s?").
std::string nullity_cell(const json& n) {
  if (n["method"] == "exact") return num(n["exact"]);
  return num(n["value"]) + (n["verified"].get<bool>() ? "s" : "s?");
}
}  // namespace

void drop_times(json& report) {
  if (report.is_array())
    for (auto& v : report) drop_times(v);
  if (!report.is_object()) return;
  report.erase("seconds");
  report.erase("peak_rss_mib");
  for (auto& [key, v] : report.items()) drop_times(v);
}

void print_solve_table(std::ostream& os, const json& r) {
  os << r["scene"].get<std::string>() << ": " << r["problem"]["solution"].get<std::string>() << ", p = " << r["p"]
     << ", m = " << r["m"] << ", enriched " << r["enriched"].get<std::string>() << ", engine "
     << r["engine"].get<std::string>() << ", quadrature "
     << (r["quadrature"].is_string() ? std::string("chosen per level") : r["quadrature"].dump() + " Gauss points per cell")
     << "\n";
  os << std::left << std::setw(4) << "lvl" << std::setw(9) << "elems" << std::setw(16) << "dofs fe+part"
     << std::setw(12) << "null ex/qr" << std::setw(10) << "nnz" << std::setw(11) << "L2 error" << std::setw(7)
     << "order" << std::setw(11) << "H1 error" << std::setw(7) << "order" << std::setw(15) << "quad (status)" << std::setw(19) << "quad est L2/H1"
     << std::setw(10) << "cond/FE"
     << std::setw(26) << "asm/fact/solve s" << "MiB\n";
  for (const auto& L : r["levels"]) {
    const auto& n = L["nullity"];
    const auto& q = L["quadrature"];
    std::string cond = "-";
    if (L.contains("cond1_estimate"))
      cond = num(json(L["cond1_estimate"].get<double>() / L["cond1_estimate_fe"].get<double>()), 1);
    os << std::left << std::setw(4) << L["level"].get<int>() << std::setw(9) << L["elements"].get<long>()
       << std::setw(16) << (std::to_string(L["dofs_fe"].get<long>()) + "+" + std::to_string(L["dofs_particle"].get<long>()))
       << std::setw(12) << (nullity_cell(n) + "/" + num(at(n, "spqr_double"))) << std::setw(10)
       << L["nnz"].get<long>() << std::setw(11) << num(L["error_l2"], 2) << std::setw(7)
       << num(at(L, "order_l2"), 2, true) << std::setw(11) << num(L["error_h1"], 2) << std::setw(7)
       << num(at(L, "order_h1"), 2, true) << std::setw(15)
       << (std::to_string(q["points"].get<int>()) + " (" + q["status"].get<std::string>() + ")") << std::setw(19)
       << (num(at(q, "estimate_l2"), 1) + "/" + num(at(q, "estimate_h1"), 1)) << std::setw(10) << cond << std::setw(26)
       << (num(at(at(L, "seconds"), "assembly"), 2, true) + "/" + num(at(at(L, "seconds"), "factorisation"), 2, true) + "/" +
           num(at(at(L, "seconds"), "solve"), 2, true))
       << num(at(L, "peak_rss_mib"), 0, true) << "\n";
    if (L.contains("twin"))
      os << "    twin " << L["twin"]["engine"].get<std::string>() << ": L2 error " << num(L["twin"]["error_l2"], 3)
         << ", |u_double − u_twin|: L2 " << num(L["twin"]["difference_l2"], 2) << ", coefficients max "
         << num(L["twin"]["coefficient_difference_max"], 2) << "\n";
    if (L.contains("fe_equal_dofs"))
      os << "    FE alone, " << L["fe_equal_dofs"]["dofs"] << " dofs: L2 error "
         << num(L["fe_equal_dofs"]["error_l2"], 3) << ", H1 error " << num(L["fe_equal_dofs"]["error_h1"], 3) << "\n";
  }
  if (r.contains("checks"))
    for (const auto& [name, c] : r["checks"].items()) {
      os << "check " << name << ": ";
      if (c.contains("levels_off")) {
        os << c["expected"].get<std::string>();
        if (!c["holds"].get<bool>()) os << ", not at levels " << c["levels_off"].dump();
      } else {
        os << "expected " << c["expected"] << ", observed " << num(c["observed"], 2, true);
      }
      os << (c["holds"].get<bool>() ? "  holds" : "  FAILS") << "\n";
    }
}

std::string solve_csv(const json& r) {
  std::ostringstream os;
  os << "level,elements,h,rho,dofs,dofs_fe,dofs_particle,dropped,nullity,nullity_spqr_double,nnz,error_l2,order_l2,"
        "error_h1,order_h1,cond1,cond1_fe,seconds_assembly,seconds_factorisation,seconds_solve,seconds_total,"
        "peak_rss_mib,twin_difference_l2,fe_equal_dofs_error_l2,quadrature_points,quadrature_estimate_l2,"
        "quadrature_estimate_h1,quadrature_status\n";
  os << std::setprecision(17);
  auto v = [&](const json& j) {
    if (j.is_null()) return std::string();
    std::ostringstream s;
    s << std::setprecision(17) << j;
    return s.str();
  };
  for (const auto& L : r["levels"])
    os << L["level"] << "," << L["elements"] << "," << v(L["h"]) << "," << v(L["rho"]) << "," << L["dofs"] << ","
       << L["dofs_fe"] << "," << L["dofs_particle"] << "," << L["dropped"] << "," << L["nullity"]["value"] << ","
       << v(at(L["nullity"], "spqr_double")) << "," << L["nnz"] << "," << v(L["error_l2"]) << ","
       << v(at(L, "order_l2")) << "," << v(L["error_h1"]) << "," << v(at(L, "order_h1")) << ","
       << v(at(L, "cond1_estimate")) << "," << v(at(L, "cond1_estimate_fe")) << "," << v(at(at(L, "seconds"), "assembly"))
       << "," << v(at(at(L, "seconds"), "factorisation")) << "," << v(at(at(L, "seconds"), "solve")) << ","
       << v(at(at(L, "seconds"), "total")) << "," << v(at(L, "peak_rss_mib")) << ","
       << (L.contains("twin") ? v(L["twin"]["difference_l2"]) : "") << ","
       << (L.contains("fe_equal_dofs") ? v(L["fe_equal_dofs"]["error_l2"]) : "") << "," << L["quadrature"]["points"]
       << "," << v(at(L["quadrature"], "estimate_l2")) << "," << v(at(L["quadrature"], "estimate_h1")) << ","
       << L["quadrature"]["status"].get<std::string>() << "\n";
  return os.str();
}

namespace {
// DIR/<scene>_convergence: one set of files per scene, so that several
// scenes can be plotted into one directory.
std::string solve_plot_stem(const std::string& dir, const json& r) {
  return dir + "/" + std::filesystem::path(r["scene"].get<std::string>()).stem().string() + "_convergence";
}
}  // namespace

std::string solve_plot_png(const std::string& dir, const json& r) { return solve_plot_stem(dir, r) + ".png"; }

void write_solve_plot(const std::string& dir, const json& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("cannot create the plot directory " + dir + ": " + ec.message());
  std::ostringstream dat;
  dat << std::setprecision(17) << "# dofs h error_l2 error_h1 fe_equal_dofs fe_error_l2\n";
  for (const auto& L : r["levels"]) {
    dat << L["dofs"] << " " << L["h"] << " " << L["error_l2"] << " " << L["error_h1"];
    if (L.contains("fe_equal_dofs")) dat << " " << L["fe_equal_dofs"]["dofs"] << " " << L["fe_equal_dofs"]["error_l2"];
    dat << "\n";
  }
  const bool fe = !r["levels"].empty() && r["levels"][0].contains("fe_equal_dofs");
  const std::string stem = solve_plot_stem(dir, r), data = stem + ".dat";
  std::ostringstream figure;
  figure << "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\nset xlabel 'DOFs'\n"
         << "set ylabel 'error'\nset key bottom left noenhanced\nset grid\nset title "
         << gnuplot_quoted(r["scene"].get<std::string>() + " (p = " + r["p"].dump() + ", m = " + r["m"].dump() + ")")
         << " noenhanced\nplot " << gnuplot_quoted(data)
         << " using 1:3 with linespoints lw 2 pt 7 title 'L2, enriched', '' using 1:4 with linespoints lw 2 pt 7 "
            "title 'H1 seminorm, enriched'"
         << (fe ? ", '' using 5:6 with linespoints lw 2 pt 7 title 'L2, FE alone, equal DOFs'" : "");
  // Theorem 3.2's orders as reference slopes, DOFs^(−order) in 1D (h ∝ 1/DOFs),
  // a factor 4 below the last level so they do not hide the data.
  const auto& levels = r["levels"];
  if (levels.size() >= 2) {
    const auto& last = levels.back();
    const double x0 = last["dofs"].get<double>(), m = r["m"].get<double>();
    const struct { double order, y0; const char* name; } refs[] = {
        {m + 1, last["error_l2"].get<double>(), "L2"}, {m, last["error_h1"].get<double>(), "H1"}};
    int dt = 2;
    for (const auto& ref : refs) {
      if (!(ref.y0 > 0)) continue;
      std::ostringstream line;
      line << std::setprecision(10) << (ref.y0 / 4) << "*(x/" << x0 << ")**(" << -ref.order << ")";
      figure << ", \\\n     " << line.str() << " with lines dt " << dt++ << " lw 1.5 lc rgb 'gray30' title '"
             << ref.name << " reference slope " << -ref.order << " (Theorem 3.2)'";
    }
  }
  figure << "\n";
  write_file_atomically(data, dat.str());
  run_gnuplot({stem + ".gp", "set terminal pngcairo size 800,600 enhanced\n", {{solve_plot_png(dir, r), figure.str()}}});
}

bool check_solve_report(json& r) {
  bool all = true;
  // The quadrature: within its share of the error, or at round-off, at every level.
  json off = json::array();
  for (const auto& L : r["levels"])
    if (const auto st = L["quadrature"]["status"].get<std::string>(); st != "met" && st != "round-off")
      off.push_back(L["level"]);
  r["checks"]["quadrature"] = {{"expected", "estimate within 1/100 of the error, or at round-off, at every level"},
                               {"levels_off", off},
                               {"holds", off.empty()}};
  all = all && off.empty();
  // The patch test (u in the space): the twin, free of the primary's
  // round-off, is off u by its quadrature error alone, which the estimate
  // bounds (the estimate compares the rule below the twin's).
  if (r.value("patch_test", false)) {
    json failed = json::array();
    int judged = 0;
    for (const auto& L : r["levels"]) {
      if (!L.contains("twin")) continue;
      ++judged;
      const auto& q = L["quadrature"];
      const bool ok = q.contains("estimate_l2") && L["twin"]["error_l2"].get<double>() <= q["estimate_l2"].get<double>() &&
                      L["twin"]["error_h1"].get<double>() <= q["estimate_h1"].get<double>();
      if (!ok) failed.push_back(L["level"]);
    }
    json c{{"expected", "u in the space: the twin's error within the quadrature estimate at every level with a twin"},
           {"levels_off", failed}, {"levels_judged", judged}, {"holds", judged > 0 && failed.empty()}};
    if (judged == 0) c["expected"] = "u in the space: not judged, no level has a twin (solve.twin)";
    r["checks"]["patch_test"] = c;
    all = all && c["holds"].get<bool>();
  }
  for (const std::string norm : {"l2", "h1"}) {
    const std::string key = "expected_order_" + norm;
    if (!r.contains(key) || r["levels"].size() < 2) continue;
    const json& last = r["levels"].back();
    const json observed = at(last, "order_" + norm);
    const bool holds = !observed.is_null() && observed.get<double>() >= r[key].get<double>() - order_slack;
    r["checks"]["order_" + norm] = {{"expected", r[key]}, {"observed", observed}, {"slack", order_slack}, {"holds", holds}};
    all = all && holds;
  }
  return all;
}

}  // namespace enrich::solve
