// A point-cloud scene: plain MLS on particles in d = 1, 2 or 3 dimensions.
// Every number is an exact rational, rounded once into each engine's scalar
// (instantiate_cloud<S>).
//
//   [cloud]       dimension = d, positions = [[x, y], ...] | positions_csv = "file.csv",
//                 dilation = ρ, window = "wendland-c2", form = "radial" | "tensor"
//   [window]      the window's parameters, as in a 1D scene
//   [enrichment]  consistency = m (total degree), mode = "mls" (the only one)
//   [sample]      points = [[x, y], ...] | points_csv = "file.csv" |
//                 grid = { lower = [..], upper = [..], counts = [..] }, derivatives = K ≤ 2,
//                 diffuse = true (the GMLS coefficients of the same orders)
//
// A CSV file holds one point a line, d numbers separated by commas (read
// exactly, as scene numbers are); blank lines and lines starting with '#' are
// skipped. Its path is relative to the scene's folder.
#pragma once

#include "arith/engine_spec.hpp"
#include "arith/errors.hpp"
#include "arith/scalar.hpp"
#include "model/cloud.hpp"

#include <string>
#include <vector>

namespace enrich {

struct CloudSamplePoint {
  std::vector<Rational> x;  ///< d coordinates
  std::string text;         ///< "(1/4, 1/2)"
};

struct CloudSpec {
  std::string path;
  int d = 2;
  std::vector<Rational> particles;  ///< particle j at [j d, j d + d)
  Rational rho;
  CloudWindow window{Window(WindowKind::wendland_c2), WindowForm::radial};
  int m = 1;
  std::vector<CloudSamplePoint> points;
  int K = 0;
  bool diffuse = false;
  int size() const { return static_cast<int>(particles.size()) / d; }
};

/// True when the TOML text has a [cloud] table (a point-cloud scene).
bool is_cloud_scene(const std::string& text, const std::string& origin);

/// Reads and validates a cloud scene; throws BadInput naming the field and value.
CloudSpec read_cloud_scene(const std::string& path);
CloudSpec parse_cloud_scene(const std::string& text, const std::string& origin);

/// Throws BadInput naming `field` when `engine` cannot evaluate the cloud
/// (the exact engine and a window that is not rational).
void check_cloud_engine(const CloudSpec& cloud, const EngineSpec& engine, const std::string& field);

/// "(1/4, 1/2)": a point as the scene's texts and the commands print it.
std::string cloud_point_text(const std::vector<Rational>& x);

/// A point "x,y[,z]" of the command line (exact numbers), d coordinates.
CloudSamplePoint parse_cloud_point(const CloudSpec& cloud, const std::string& text, const std::string& field);

/// The cloud rounded into S (each number once).
template <class S>
Cloud<S> instantiate_cloud(const CloudSpec& spec) {
  Cloud<S> c{spec.d, {}, ScalarTraits<S>::from_rational(spec.rho), spec.window, spec.m};
  c.points.reserve(spec.particles.size());
  for (const auto& q : spec.particles) c.points.push_back(ScalarTraits<S>::from_rational(q));
  return c;
}

}  // namespace enrich
