// The α^(k) round-off allowance of lib/golden/allowance.hpp against its
// definition, recomputed another way (issue 11, a guard for the mutation
// harness; the other guards of the numeric core are in test_core_guards.cpp,
// doctest's main in guards_main.cpp).
//
// allowance.hpp bounds |α̂^(k) − α^(k)| by Σ_{t≤k} |A_{k,t}| e^(t): the local
// errors
//   e^(t) = |δT^(t)| + Σ_{s<t} C(t,s) |δM^(t−s)| |α̂^(s)| + γ_r (|T^(t)| + Σ_{s<t} C(t,s) |M|^(t−s) |α̂^(s)|)
//           + (|δM^(0)| + γ_{3(m+1)} Pᵀ|L̂||Û|) |α̂^(t)|
// (GEPP's backward error, Higham Theorem 9.4; γ_r the rounding of the
// recursion's right-hand side) propagated through the operators A_{k,t} =
// ∂α^(k)/∂T^(t) of the recursion α^(k) = M⁻¹[T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)].
// Here A_{k,t} is not built from allowance.hpp's formula for it but measured:
// the recursion is solved in exact rationals with T^(t) = e_i, one column at
// a time. |δT|, |δM| and |M| are allowance.hpp's own (T, gram bounds).
#include <doctest/doctest.h>

#include "golden/allowance.hpp"
#include "scene/scene.hpp"

#include <Eigen/LU>

#include <cmath>
#include <string>
#include <vector>

using namespace enrich;

namespace {

template <class S>
Matrix<Rational> exact(const Matrix<S>& a) {
  Matrix<Rational> out(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.size(); ++i) out.data()[i] = ScalarTraits<S>::to_rational(a.data()[i]);
  return out;
}

double norm_inf(const Matrix<double>& a) { return a.cwiseAbs().rowwise().sum().maxCoeff(); }

}  // namespace

TEST_CASE("golden allowance: α^(k)'s is Σ_t |∂α^(k)/∂T^(t)| e^(t) with GEPP's γ_{3(m+1)}, the sensitivities solved exactly") {
  long compared = 0;
  for (const char* file : {"data/scenes/golden/p1_cubic_uniform.toml", "data/scenes/golden/p2_quartic_nonuniform.toml",
                           "data/scenes/golden/p3_cubic_nonuniform_mesh.toml"}) {
    const SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/" + file);
    const Problem<double> pb = instantiate<double>(scene);
    const int m = pb.m, K = scene.K;
    const double eps = std::numeric_limits<double>::epsilon();
    Evaluator<double> point(pb, K, core::update_default | core::update_inverse,
                            EvalOptions{Basis::scaled, core::Factorisation::lu});
    for (const auto& sp : scene.points) {
      const double x = ScalarTraits<double>::from_rational(sp.x);
      const auto& ev = point.reinit(x, sp.text);
      const auto al = golden::point_allowances(pb, point);
      INFO(file << ", x = " << sp.text);

      // A_{k,t}, column i: the exact recursion with T^(t) = e_i, T^(s≠t) = 0.
      std::vector<Matrix<Rational>> M;
      for (int k = 0; k <= K; ++k) M.push_back(exact(ev.gram[k]));
      const Eigen::FullPivLU<Matrix<Rational>> lu0(M[0]);
      std::vector<std::vector<Matrix<Rational>>> A(K + 1, std::vector<Matrix<Rational>>(K + 1));
      for (int t = 0; t <= K; ++t)
        for (int k = t; k <= K; ++k) A[k][t] = Matrix<Rational>::Zero(m + 1, m + 1);
      for (int t = 0; t <= K; ++t)
        for (int i = 0; i <= m; ++i) {
          std::vector<Vector<Rational>> a(K + 1, Vector<Rational>::Zero(m + 1));
          for (int k = t; k <= K; ++k) {
            Vector<Rational> rhs = Vector<Rational>::Zero(m + 1);
            if (k == t) rhs(i) = 1;
            for (int s = t; s < k; ++s) rhs -= binomial<Rational>(k, s) * (M[k - s] * a[s]);
            a[k] = lu0.solve(rhs);
            A[k][t].col(i) = a[k];
          }
        }

      // The local errors e^(t), with the backward error of the LU the engine used.
      const Eigen::PartialPivLU<Matrix<double>> lu(ev.gram[0]);
      const Matrix<double> LU = lu.matrixLU();
      const Matrix<double> Labs = Matrix<double>(LU.triangularView<Eigen::UnitLower>()).cwiseAbs();
      const Matrix<double> Uabs = Matrix<double>(LU.triangularView<Eigen::Upper>()).cwiseAbs();
      const Matrix<double> gepp = 3.0 * (m + 1) * eps * (lu.permutationP().transpose() * (Labs * Uabs));
      const double rounding = golden::count::recursion_rhs(m, K) * eps;
      std::vector<Vector<double>> e(K + 1);
      for (int t = 0; t <= K; ++t) {
        const Vector<double> at = ev.alpha[t].cwiseAbs();
        Vector<double> terms = ev.T[t].cwiseAbs();
        e[t] = al.T[t].allowance.col(0) + (al.gram[0].allowance + gepp) * at;
        for (int s = 0; s < t; ++s) {
          const Vector<double> as = ev.alpha[s].cwiseAbs();
          e[t] += binomial<double>(t, s) * (al.gram[t - s].allowance * as);
          terms += binomial<double>(t, s) * (al.gram[t - s].scale * as);
        }
        e[t] += rounding * terms;
      }
      // allowance.hpp forms A_{k,t} in double from the computed M⁻¹: each
      // entry within about κ∞(M) ε of the exact one relative to the row's
      // scale (one inverse, then up to K products with M^(k−s) and M⁻¹), and
      // the sums of nonnegative terms add (m + 1)(K + 1) + 4 roundings.
      const double kappa = norm_inf(ev.gram[0]) * norm_inf(lu.inverse());
      const double tol = ((K + 1) * 8 * kappa + (m + 1) * (K + 1) + 4) * eps;
      for (int k = 0; k <= K; ++k) {
        Vector<Rational> expected = Vector<Rational>::Zero(m + 1);
        for (int t = 0; t <= k; ++t) {
          Matrix<Rational> absA = A[k][t];
          for (Eigen::Index q = 0; q < absA.size(); ++q) absA.data()[q] = abs(absA.data()[q]);
          expected += absA * exact(Matrix<double>(e[t]));
        }
        for (int r = 0; r <= m; ++r) {
          const double want = to_double(expected(r)), got = al.alpha[k].allowance(r, 0);
          INFO("k = " << k << ", r = " << r << ", κ∞ = " << kappa);
          CHECK(std::abs(got - want) <= tol * want);
          ++compared;
        }
      }
    }
  }
  CHECK(compared > 100);
}
