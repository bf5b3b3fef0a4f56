#include "prove/prove_report.hpp"

#include "arith/scalar.hpp"
#include "prove/exact_poly.hpp"

#include <iomanip>
#include <sstream>

namespace enrich::prove {

namespace {

/// {"lo", "hi"} in decimals, rounded outwards.
nlohmann::json interval(const Rational& lo, const Rational& hi, int digits) {
  return {{"lo", decimal(lo, digits, false)}, {"hi", decimal(hi, digits, true)}};
}

/// An exact point (or number) as "n/d", an enclosure as {"lo", "hi"}.
nlohmann::json located(const std::pair<Rational, Rational>& x, int digits) {
  if (x.first == x.second) return rational_string(x.first);
  return interval(x.first, x.second, digits);
}

/// The same in the table: "n/d" or "[lo, hi]".
std::string located_text(const std::pair<Rational, Rational>& x, int digits) {
  if (x.first == x.second) return rational_string(x.first);
  return "[" + decimal(x.first, digits, false) + ", " + decimal(x.second, digits, true) + "]";
}

}  // namespace

void print_table(std::ostream& out, const SceneProof& proof, int digits, bool times) {
  out << proof.scene << ": " << proof.intervals << " interval(s) between breakpoints";
  if (times) out << ", " << std::fixed << std::setprecision(2) << proof.seconds << " s";
  out << "\n";
  out.unsetf(std::ios::fixed);
  out << "  " << std::left << std::setw(15) << "claim" << std::setw(10) << "status" << std::setw(16) << "examined"
      << "sharpness / what\n";
  for (const auto& c : proof.claims) {
    std::ostringstream seen;
    seen << c.examined << " " << (c.unit.empty() ? "-" : c.unit.substr(0, c.unit.find(' ')));
    std::string what;
    if (c.status == "refuted") {
      what = (c.counterexample ? "x = " + located_text(*c.counterexample, digits) + ": " : std::string()) +
             c.counterexample_what;
    } else if (c.enclosure) {
      what = "C^M in " + located_text(*c.enclosure, digits) + ", >= lo at x = " + located_text(*c.argmax, digits);
    } else if (c.sharpness) {
      what = located_text(*c.sharpness, digits) + " at x = " + located_text(*c.argmax, digits) + " (" +
             c.argmax_where + ")";
    }
    if (!c.note.empty()) what += (what.empty() ? "" : "; ") + c.note;
    out << "  " << std::left << std::setw(15) << c.name << std::setw(10) << c.status << std::setw(16) << seen.str()
        << what << "\n";
  }
  out << "  methods:\n";
  for (const auto& c : proof.claims)
    if (!c.method.empty()) out << "    " << std::left << std::setw(15) << c.name << c.method << "\n";
}

nlohmann::json to_json(const SceneProof& proof, int digits) {
  nlohmann::json claims = nlohmann::json::array();
  for (const auto& c : proof.claims) {
    nlohmann::json j{{"name", c.name},     {"status", c.status}, {"intervals", c.examined},
                     {"unit", c.unit},     {"skipped", c.skipped}, {"method", c.method}};
    if (c.sharpness) {
      const bool exact = c.sharpness->first == c.sharpness->second;
      j["sharpness"] = interval(c.sharpness->first, c.sharpness->second, digits);
      j["sharpness"]["exact"] = exact;
      if (exact) j["sharpness"]["value"] = rational_string(c.sharpness->first);
    }
    if (!c.cases.empty()) {
      nlohmann::json cases = nlohmann::json::array();
      for (const auto& cs : c.cases) {
        nlohmann::json one = interval(cs.lo, cs.hi, digits);
        one["r"] = cs.r;
        one["k"] = cs.k;
        cases.push_back(one);
      }
      j["cases"] = cases;
    }
    if (c.enclosure)
      j["enclosure"] = interval(c.enclosure->first, c.enclosure->second, digits);
    if (c.argmax) {
      j["argmax"] = located(*c.argmax, digits);
      if (!c.argmax_where.empty()) j["argmax_case"] = c.argmax_where;
    }
    if (c.status == "refuted") {
      j["counterexample"] = {{"what", c.counterexample_what}};
      if (c.counterexample) {
        if (c.counterexample->first == c.counterexample->second)
          j["counterexample"]["x"] = rational_string(c.counterexample->first);
        else
          j["counterexample"]["enclosure"] = located(*c.counterexample, digits);
      }
    }
    if (!c.note.empty()) j["note"] = c.note;
    claims.push_back(j);
  }
  return {{"scene", proof.scene}, {"intervals", proof.intervals}, {"claims", claims}};
}

}  // namespace enrich::prove
