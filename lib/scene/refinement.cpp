#include "scene/refinement.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace enrich {

std::vector<Rational> subdivide(const std::vector<Rational>& ascending, long n) {
  const auto& v = ascending;
  std::vector<Rational> out;
  out.reserve((v.size() - 1) * static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    for (long s = 0; s < n; ++s) out.push_back(v[i] + (v[i + 1] - v[i]) * Rational(s, n));
  out.push_back(v.back());
  return out;
}

SceneSpec subdivide(const SceneSpec& base, long mesh, long particles) {
  require_one_dilation(base, "a refinement by subdivision");
  SceneSpec out = base;
  if (mesh != 1) out.vertices = subdivide(base.vertices, mesh);
  if (particles != 1) {
    out.particles = subdivide(base.particles, particles);
    out.rho = base.rho / particles;
  }
  return out;
}

namespace {

// Tiles `v` into r copies; copy k keeps y in [a, b], the first copy also
// y < a, the last also y > b.
std::vector<Rational> tile(const std::vector<Rational>& v, const Rational& a, const Rational& b, int r) {
  std::vector<Rational> out;
  const Rational step = (b - a) / r;
  for (int k = 0; k < r; ++k)
    for (const auto& y : v) {
      if ((y < a && k > 0) || (y > b && k < r - 1)) continue;
      out.push_back(a + (y - a) / r + step * k);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

SceneSpec tile(const SceneSpec& scene, int r) {
  SceneSpec out = scene;
  if (r == 1) return out;
  require_one_dilation(scene, "a refinement by tiling (level " + std::to_string(r) + ")");
  out.vertices = tile(scene.vertices, scene.a(), scene.b(), r);
  out.particles = tile(scene.particles, scene.a(), scene.b(), r);
  out.rho = scene.rho / r;
  out.points.clear();
  out.path = scene.path + " (refined ×" + std::to_string(r) + ")";
  return out;
}

void check_refinement_limits(const SceneSpec& base, int levels, const std::string& field, bool mesh, bool particles) {
  const SceneLimits limits;
  // Each bisection doubles the elements and puts a particle between every
  // two neighbours; long double holds 2^l for any level asked for.
  const long double twice = std::ldexp(1.0L, levels - 1);
  const long double elements = static_cast<long double>(base.vertices.size() - 1) * (mesh ? twice : 1);
  const long double count = static_cast<long double>(base.particles.size() - 1) * (particles ? twice : 1) + 1;
  auto refuse = [&](const char* what, long double n, long limit) {
    throw BadInput(base.path + ": " + field, std::to_string(levels),
                   "level " + std::to_string(levels - 1) + " would have " + std::to_string(static_cast<long long>(n)) +
                       " " + what + ", more than the limit of " + std::to_string(limit));
  };
  if (elements > limits.max_elements) refuse("elements", elements, limits.max_elements);
  if (count > limits.max_particles) refuse("particles", count, limits.max_particles);
}

}  // namespace enrich
