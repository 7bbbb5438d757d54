// The MPS operators against analytic fields, in 2D and 3D.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "../lattice.hpp"
#include "mps/operators/point_operators.hpp"
#include "mps/operators/reference_values.hpp"
#include "mps/pressure/pressure_gradient.hpp"

namespace mps {
namespace {

template <class T>
class Operators : public ::testing::Test {};
template <int D>
struct Dim {
  static constexpr int value = D;
};
using Dims = ::testing::Types<Dim<2>, Dim<3>>;
TYPED_TEST_SUITE(Operators, Dims);

constexpr Real l0 = 0.01;

TEST(ReferenceValues, TwoDimensionalLatticeSums) {
  // r_e = 2.1 l0: 4 neighbours at l0, 4 at sqrt(2) l0, 4 at 2 l0
  const Real w1 = 2.1 - 1, w2 = 2.1 / std::sqrt(2.0) - 1, w3 = 2.1 / 2 - 1;
  const auto ref = lattice_reference<2>(2.1 * l0, l0);
  EXPECT_NEAR(ref.n0, 4 * (w1 + w2 + w3), 1e-12);
  EXPECT_NEAR(ref.lambda, l0 * l0 * 4 * (w1 + 2 * w2 + 4 * w3) / ref.n0, 1e-15);
  // lattice points at exactly r_e carry w = 0 and are excluded by the same strict test
  const auto four = lattice_reference<2>(4.0 * l0, l0);
  EXPECT_NEAR(four.n0, lattice_reference<2>(4.0 * l0 * (1 - 1e-12), l0).n0, 1e-9);
}

TEST(Weight, WithinCountIsWithinAsZeroOrOne) {
  const Weight w(2.1 * l0);
  const Real r2e = (2.1 * l0) * (2.1 * l0);
  for (const Real r2 : {0.0, -1e-30, 1e-30, 0.5 * r2e, std::nextafter(r2e, 0.0), r2e, 2 * r2e,
                        std::numeric_limits<Real>::quiet_NaN()})
    EXPECT_EQ(w.within_count(r2), w.within(r2) ? 1 : 0) << r2;
}

TYPED_TEST(Operators, NumberDensityOfTheLatticeInteriorIsN0) {
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 12 : 8;
  auto p = test::lattice<D>(n, l0);
  NeighborSearch<D> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const Real n0 = lattice_reference<D>(2.1 * l0, l0).n0;
  int checked = 0;
  for (Index i = 0; i < p.size(); ++i) {
    if (!test::interior(p, i, n, l0, 2.2 * l0)) continue;
    EXPECT_NEAR(number_density_at(i, s), n0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TYPED_TEST(Operators, LaplacianOfAQuadraticIsExactOnTheLattice) {
  // phi = |x|^2: lap phi = 2d everywhere
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 14 : 10;
  auto p = test::lattice<D>(n, l0);
  NeighborSearch<D> search({4.0 * l0}, {});
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(4.0 * l0), Weight(4.0 * l0)};
  const auto ref = lattice_reference<D>(4.0 * l0, l0);
  std::vector<Real> phi(p.size());
  for (Index i = 0; i < p.size(); ++i) phi[i] = p.position[i].squaredNorm();
  int checked = 0;
  for (Index i = 0; i < p.size(); ++i) {
    if (!test::interior(p, i, n, l0, 4.1 * l0)) continue;
    const Real lap = 2.0 * D / (ref.lambda * ref.n0) * laplacian_sum_at(i, s, std::span<const Real>(phi));
    EXPECT_NEAR(lap, 2.0 * D, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TYPED_TEST(Operators, DivergenceOfALinearFieldIsItsTraceInTheInterior) {
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 12 : 8;
  auto p = test::lattice<D>(n, l0);
  NeighborSearch<D> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const Real n0 = lattice_reference<D>(2.1 * l0, l0).n0;
  Mat<D> a;
  for (int r = 0; r < D; ++r)
    for (int c = 0; c < D; ++c) a(r, c) = 0.3 * r - 0.7 * c + (r == c ? 1.5 + r : 0.2);
  std::vector<Vec<D>> u(p.size());
  for (Index i = 0; i < p.size(); ++i) u[i] = a * p.position[i] + Vec<D>::Constant(0.4);
  int checked = 0;
  for (Index i = 0; i < p.size(); ++i) {
    if (!test::interior(p, i, n, l0, 2.2 * l0)) continue;
    EXPECT_NEAR(divergence_at(i, s, std::span<const Vec<D>>(u), n0), a.trace(), 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

/// Gradient of P = c + g . x at the central particle of a lattice block, by the given method.
template <int D>
Vec<D> linear_field_gradient(Real jitter, GradientMethod method, const Vec<D>& g, unsigned seed) {
  const int n = D == 2 ? 12 : 8;
  auto p = test::lattice<D>(n, l0, jitter, seed);
  NeighborSearch<D> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  std::vector<Real> pressure(p.size());
  for (Index i = 0; i < p.size(); ++i) pressure[i] = 1000 + g.dot(p.position[i]);
  GradientSettings settings;
  settings.method = method;
  settings.reference = GradientReference::own;
  settings.min_eigenvalue = 0;
  const Real n0 = lattice_reference<D>(2.1 * l0, l0).n0;
  return pressure_gradient_at(test::central_particle(p), s, std::span<const Real>(pressure), n0, settings,
                              AnyNeighbor{})
      .gradient;
}

// Still water, P = rho g (top - z), on a disordered lattice block (each coordinate moved by up to 0.1 l0):
// over the particles below the top rows' reach, the corrected gradient with the particle's own pressure as
// reference is exact for the linear field, while the neighbours' minimum adds (P_i - P_min) C_i sum_j r_ij /
// r_ij^2 w_ij, a push away from the nearest neighbours that averages to nothing only where the neighbours
// stand evenly (docs/validation.md, "3D still water").
TYPED_TEST(Operators, TheOwnPressureReferenceIsExactForStillWaterOnADisorderedLattice) {
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 14 : 8;
  auto p = test::lattice<D>(n, l0, 0.1, 5);
  NeighborSearch<D> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const Real rho_g = 9810, top = n * l0, n0 = lattice_reference<D>(2.1 * l0, l0).n0;
  std::vector<Real> pressure(p.size());
  for (Index i = 0; i < p.size(); ++i) pressure[i] = rho_g * (top - p.position[i][D - 1]);
  GradientSettings g;
  g.method = GradientMethod::corrected;
  g.min_eigenvalue = 0;
  Real own = 0, minimum = 0, largest = 0;
  int count = 0;
  for (Index i = 0; i < p.size(); ++i) {
    if (!test::interior(p, i, n, l0, 2.2 * l0)) continue;
    g.reference = GradientReference::own;
    const Real z_own =
        pressure_gradient_at(i, s, std::span<const Real>(pressure), n0, g, AnyNeighbor{}).gradient[D - 1];
    g.reference = GradientReference::minimum;
    const Real z_min =
        pressure_gradient_at(i, s, std::span<const Real>(pressure), n0, g, AnyNeighbor{}).gradient[D - 1];
    EXPECT_NEAR(z_own, -rho_g, 1e-9 * rho_g) << "particle " << i;
    own += -z_own / rho_g, minimum += -z_min / rho_g;
    largest = std::max(largest, std::abs(z_min / rho_g + 1));
    ++count;
  }
  ASSERT_GT(count, 0);
  std::printf(
      "%dD still water on a disordered lattice, %d particles: mean -dP/dz / (rho g) %.4f (own), %.4f "
      "(minimum; the largest departure %.3f)\n",
      D, count, own / count, minimum / count, largest);
  EXPECT_GT(largest, 0.02);  // the minimum's term is not small particle by particle
}

TYPED_TEST(Operators, ZerothOrderGradientIsExactOnTheLatticeOnly) {
  constexpr int D = TypeParam::value;
  Vec<D> g;
  for (int d = 0; d < D; ++d) g[d] = 9.81 * (d + 1) - 4;
  const Vec<D> on_lattice = linear_field_gradient<D>(0, GradientMethod::zeroth_order, g, 1);
  EXPECT_LT((on_lattice - g).norm(), 1e-9 * g.norm());
  // on a perturbed lattice the zeroth-order form is off by percents
  const Vec<D> perturbed = linear_field_gradient<D>(0.2, GradientMethod::zeroth_order, g, 7);
  EXPECT_GT((perturbed - g).norm(), 1e-3 * g.norm());
}

TYPED_TEST(Operators, CorrectedGradientReproducesALinearFieldOnAPerturbedLattice) {
  constexpr int D = TypeParam::value;
  Vec<D> g;
  for (int d = 0; d < D; ++d) g[d] = 3.0 - 2.5 * d;
  for (unsigned seed : {3u, 11u, 42u}) {
    const Vec<D> corrected = linear_field_gradient<D>(0.2, GradientMethod::corrected, g, seed);
    EXPECT_LT((corrected - g).norm(), 1e-10 * g.norm()) << "seed " << seed;
  }
}

TYPED_TEST(Operators, MinimumPressureGradientRepelsFromEveryNeighbour) {
  // with Phat_i every term is P_j - Phat_i >= 0: a uniform field gives zero, a single high neighbour pushes
  // away
  constexpr int D = TypeParam::value;
  const int n = 7;
  auto p = test::lattice<D>(n, l0);
  NeighborSearch<D> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const Index c = test::central_particle(p);
  std::vector<Real> pressure(p.size(), 500.0);
  GradientSettings settings;
  const Real n0 = lattice_reference<D>(2.1 * l0, l0).n0;
  EXPECT_LT(pressure_gradient_at(c, s, std::span<const Real>(pressure), n0, settings, AnyNeighbor{})
                .gradient.norm(),
            1e-9);
  const Index j = s.neighbors.of(c)[0];
  pressure[j] = 900;
  const Vec<D> grad =
      pressure_gradient_at(c, s, std::span<const Real>(pressure), n0, settings, AnyNeighbor{}).gradient;
  EXPECT_GT(grad.dot(p.position[j] - p.position[c]), 0);  // -grad P points away from the high neighbour
}

TYPED_TEST(Operators, DensityAndDivergenceAreThoseOfTheirPointOperatorsToTheBit) {
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 14 : 7;
  auto p = test::lattice<D>(n, l0, 0.25, 9);
  std::vector<Vec<D>> u(p.size());
  for (Index i = 0; i < p.size(); ++i)
    for (int d = 0; d < D; ++d) u[i][d] = std::sin(30 * p.position[i][d] + d) + 1e-3 * ((i * 31) % 7);
  const Real re = 2.1 * l0, n0 = lattice_reference<D>(re, l0).n0;
  NeighborSearch<D> search({re}, {0.4 * l0});  // with a skin: rows hold neighbours beyond the radius
  search.update(p, false, true);
  const Stencil<D> s{p.position, search.list(re), Weight(re)};
  const std::span<const Vec<D>> velocity(u);
  for (Index i = 0; i < p.size(); ++i) {
    const auto both = density_and_divergence_at(i, s, velocity, n0);
    ASSERT_EQ(both.density, number_density_at(i, s)) << "particle " << i;
    ASSERT_EQ(both.divergence, divergence_at(i, s, velocity, n0)) << "particle " << i;
  }
}

TYPED_TEST(Operators, PressureGradientIsThatOfThePointOperatorsToTheBit) {
  // pressure_gradient_at filters a row once and runs its sums over the kept neighbours: the result must be
  // the three point operators' to the bit, with rows that hold neighbours beyond the radius (a skin) and
  // neighbours that `accept` drops, for rows that fit its buffer and for rows too long for it
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 16 : 8;
  auto p = test::lattice<D>(n, l0, 0.25, 5);
  std::vector<Real> pressure(p.size());
  for (Index i = 0; i < p.size(); ++i)
    pressure[i] = 1000 * std::sin(40 * p.position[i].sum()) + 37 * static_cast<Real>((i * 7919) % 13);
  const auto accept = [](Index j) { return j % 5 != 3; };
  const Real re = 2.1 * l0, n0 = lattice_reference<D>(re, l0).n0;
  // lists to 2.5 l0 (about 20 and 65 entries a row) and to 7 l0 (about 150 in 2D, the whole block in 3D: the
  // longest take the point operators' path)
  for (const Real list_radius : {2.5 * l0, 7.0 * l0}) {
    NeighborSearch<D> search({list_radius}, {});
    search.update(p, false, true);
    const Stencil<D> s{p.position, search.list(list_radius), Weight(re)};
    for (const auto reference : {GradientReference::minimum, GradientReference::own})
      for (const auto method : {GradientMethod::zeroth_order, GradientMethod::corrected})
        for (const bool on_surface : {false, true}) {
          GradientSettings g;
          g.reference = reference;
          g.method = method;
          for (Index i = 0; i < p.size(); ++i) {
            const auto fused =
                pressure_gradient_at(i, s, std::span<const Real>(pressure), n0, g, accept, on_surface);
            const Real p_ref = reference == GradientReference::minimum
                                   ? minimum_pressure_at(i, s, std::span<const Real>(pressure), accept)
                                   : pressure[i];
            const Vec<D> sum = gradient_sum_at(i, s, std::span<const Real>(pressure), p_ref, accept);
            Vec<D> expected = (D / n0) * sum;
            bool fell_back = method == GradientMethod::corrected;
            if (method == GradientMethod::corrected && !on_surface) {
              const Mat<D> m = moment_matrix_at(i, s, accept);
              fell_back = !(smallest_eigenvalue<D>(m) >= g.min_eigenvalue * n0 / D);
              if (!fell_back) expected = m.inverse() * sum;
            }
            ASSERT_EQ(fused.fell_back, fell_back) << "particle " << i;
            for (int d = 0; d < D; ++d) ASSERT_EQ(fused.gradient[d], expected[d]) << "particle " << i;
          }
        }
  }
}

}  // namespace
}  // namespace mps

namespace mps {
namespace {

TEST(CorrectedGradient, FallsBackWhereTheNeighbourhoodIsNotFull) {
  // a lattice block: the top row is a flat free surface (smallest eigenvalue n0 / (2 d)), the centre is full
  const int n = 9;
  auto p = test::lattice<2>(n, l0);
  NeighborSearch<2> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<2> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const Real n0 = lattice_reference<2>(2.1 * l0, l0).n0;
  std::vector<Real> pressure(p.size());
  for (Index i = 0; i < p.size(); ++i) pressure[i] = 1000 * (n * l0 - p.position[i][1]);
  GradientSettings g;
  g.method = GradientMethod::corrected;
  const Index centre = test::central_particle(p);
  const Index top = (n - 1) * n + n / 2;  // middle of the top row
  const auto at = [&](Index i, bool on_surface) {
    return pressure_gradient_at(i, s, std::span<const Real>(pressure), n0, g, AnyNeighbor{}, on_surface);
  };
  EXPECT_FALSE(at(centre, false).fell_back);
  EXPECT_NEAR(smallest_eigenvalue<2>(moment_matrix_at(top, s)) / (n0 / 2), 0.5, 1e-12);
  // the default rule: a particle flagged as free surface takes the zeroth-order form, whatever its matrix
  EXPECT_TRUE(at(top, true).fell_back);
  EXPECT_FALSE(at(top, false).fell_back);   // unflagged, its matrix passes the default threshold 0.05
  EXPECT_TRUE(at(centre, true).fell_back);  // the flag decides, not the matrix
  // without the surface rule, the threshold alone decides: 0.85 sends the flat surface to the zeroth order
  g.surface_fallback = false;
  EXPECT_FALSE(at(top, true).fell_back);
  g.min_eigenvalue = 0.85;
  EXPECT_TRUE(at(top, false).fell_back);
  EXPECT_FALSE(at(centre, false).fell_back);
  // a particle with two collinear neighbours: singular moment matrix
  ParticleSet<2> line;
  for (int k = 0; k < 3; ++k) line.add({k * l0, 0}, ParticleKind::fluid);
  NeighborSearch<2> line_search({2.1 * l0}, {});
  line_search.update(line, false, true);
  const Stencil<2> ls{line.position, line_search.list(2.1 * l0), Weight(2.1 * l0)};
  const std::vector<Real> lp{1, 2, 3};
  EXPECT_TRUE(pressure_gradient_at(1, ls, std::span<const Real>(lp), n0, g, AnyNeighbor{}).fell_back);
}

}  // namespace
}  // namespace mps
