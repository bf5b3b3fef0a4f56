// A scene rounded into a scalar: the input a twin evaluates.
#pragma once

#include "model/problem.hpp"
#include "scene/scene.hpp"

namespace enrich {

/// The scene with every number replaced by the exact value of its rounding
/// into S: the input a twin evaluates to measure S's own forward error.
template <class S>
SceneSpec rounded_scene(const SceneSpec& scene, const Problem<S>& pb) {
  SceneSpec out = scene;
  auto exact = [](const S& v) { return ScalarTraits<S>::to_rational(v); };
  for (std::size_t i = 0; i < out.vertices.size(); ++i) out.vertices[i] = exact(pb.mesh.vertices()[i]);
  out.fe_nodes.clear();
  for (const S& x : pb.mesh.nodes()) out.fe_nodes.push_back(exact(x));
  for (std::size_t j = 0; j < out.particles.size(); ++j) out.particles[j] = exact(pb.particles.position(static_cast<int>(j)));
  out.rho = exact(pb.particles.rho());
  for (std::size_t j = 0; j < out.dilations.size(); ++j) out.dilations[j] = exact(pb.particles.dilation(static_cast<int>(j)));
  if (pb.particles.per_target()) out.target_factor = exact(pb.particles.target()->factor);
  for (auto& pt : out.points) pt.x = exact(ScalarTraits<S>::from_rational(pt.x));
  return out;
}

}  // namespace enrich
