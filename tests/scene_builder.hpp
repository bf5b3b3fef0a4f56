// Builds small scenes from parameters for the property tests, through the
// same reader users go through.
#pragma once

#include "scene/scene.hpp"

#include <sstream>
#include <string>

namespace enrich::test {

struct SceneParams {
  int p = 1, m = 2, K = 0, elements = 4;
  std::string window = "cubic-spline", spacing = "1/10", rho = "0.35", domain = "[0, 1]";
  std::string points = "[]", engines = "[\"double\"]";
  std::string positions;  ///< a TOML list of particle positions: written instead of the spacing
};

/// [mesh], [particles] and [enrichment]: the tables every command reads.
inline std::string shared_tables(const SceneParams& s) {
  std::ostringstream t;
  t << "[mesh]\ndomain = " << s.domain << "\nelements = " << s.elements << "\norder = " << s.p
    << "\n[particles]\n"
    << (s.positions.empty() ? "spacing = \"" + s.spacing + "\"" : "positions = " + s.positions)
    << "\ndilation = \"" << s.rho << "\"\nwindow = \""
    << s.window << "\"\n[enrichment]\nconsistency = " << s.m << "\n";
  return t.str();
}

/// The shared tables with `enrich run`'s [sample] and [checks].
inline std::string scene_text(const SceneParams& s) {
  return shared_tables(s) + "[sample]\npoints = " + s.points + "\nderivatives = " + std::to_string(s.K) +
         "\n[checks]\nengines = " + s.engines + "\n";
}

inline SceneSpec make_scene(const SceneParams& s) { return parse_scene(scene_text(s), "test-scene"); }

/// (p, m, window, K) combinations the property tests sweep: p = 1..4,
/// m up to p + 4, both rational windows, derivatives to order 2.
inline std::vector<SceneParams> property_scenes() {
  std::vector<SceneParams> out;
  const char* windows[] = {"cubic-spline", "quartic-spline"};
  int w = 0;
  for (int p = 1; p <= 4; ++p)
    for (int q = 1; q <= 4; q += (p == 1 ? 1 : 3)) {
      SceneParams s;
      s.p = p;
      s.m = p + q;
      s.K = std::min(p, 2);
      s.window = windows[w++ % 2];
      s.elements = 3;
      s.spacing = "1/20";
      // ρ/d = m + 1.5 keeps at least m + 1 particles with φ > 0 at the ends.
      s.rho = std::to_string(2 * s.m + 3) + "/40";
      out.push_back(s);
    }
  return out;
}

}  // namespace enrich::test
