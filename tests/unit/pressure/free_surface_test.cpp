// NPCD against the plain number-density test on a perturbed block of fluid with a free surface on every side.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../lattice.hpp"
#include "mps/operators/reference_values.hpp"
#include "mps/pressure/free_surface.hpp"

namespace mps {
namespace {

constexpr Real l0 = 0.01;

template <int Dim>
struct Marks {
  Index outer = 0, outer_marked = 0, inner = 0, inner_marked = 0;
};

/// Marks of a block of n^Dim particles perturbed by `jitter` l0, by layer: outer (first lattice layer) or
/// inner.
template <int Dim>
Marks<Dim> mark(FreeSurfaceMethod method, int n, Real jitter, unsigned seed) {
  auto p = test::lattice<Dim>(n, l0, jitter, seed);
  NeighborSearch<Dim> search({2.1 * l0}, {});
  search.update(p, false, true);  // no renumbering: particle i keeps its lattice index
  const Stencil<Dim> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  for (Index i = 0; i < p.size(); ++i) p.number_density[i] = number_density_at(i, s);
  FreeSurfaceSettings fs;
  fs.method = method;
  fs.beta = Dim == 3 ? 0.98 : 0.97;
  fs.npcd_min_neighbors = Dim == 3 ? 22 : 8;
  detect_free_surface<Dim>(p.size(), p.kind, s, p.number_density, lattice_reference<Dim>(2.1 * l0, l0).n0, l0,
                           fs, p.free_surface);
  Marks<Dim> m;
  for (Index i = 0; i < p.size(); ++i) {
    bool outer = false;
    for (Index k = i, d = 0; d < Dim; ++d, k /= n) outer = outer || k % n == 0 || k % n == n - 1;
    (outer ? m.outer : m.inner) += 1;
    (outer ? m.outer_marked : m.inner_marked) += p.free_surface[i];
  }
  return m;
}

template <class T>
class FreeSurfaceDetection : public ::testing::Test {};
template <int D>
struct Dim {
  static constexpr int value = D;
};
using Dims = ::testing::Types<Dim<2>, Dim<3>>;
TYPED_TEST_SUITE(FreeSurfaceDetection, Dims);

TYPED_TEST(FreeSurfaceDetection, NpcdMarksTheOuterLayerAndNothingInside) {
  constexpr int D = TypeParam::value;
  const int n = D == 2 ? 24 : 10;
  Index inner_marked_by_density = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto npcd = mark<D>(FreeSurfaceMethod::npcd, n, 0.05, seed);
    EXPECT_EQ(npcd.outer_marked, npcd.outer) << "seed " << seed;
    EXPECT_EQ(npcd.inner_marked, 0) << "seed " << seed;
    const auto density = mark<D>(FreeSurfaceMethod::number_density, n, 0.05, seed);
    EXPECT_EQ(density.outer_marked, density.outer);
    inner_marked_by_density += density.inner_marked;
  }
  // the plain test alone marks inner particles of the perturbed block: what NPCD is there to correct
  EXPECT_GT(inner_marked_by_density, 0);
}

/// `ratio(i, s, x, inner)` for the top-face particles i of an n^Dim block, at least three layers from the
/// sides, whose inner neighbours are the particles below the top layer.
template <int Dim, class Ratio>
std::vector<Real> over_top_face(int n, Real jitter, Ratio&& ratio) {
  auto p = test::lattice<Dim>(n, l0, jitter, 7);
  NeighborSearch<Dim> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<Dim> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const auto layer = [&](Index i, int d) {
    return static_cast<int>(i / static_cast<Index>(std::pow(n, d)) % n);
  };
  const auto top = [&](Index i) { return layer(i, Dim - 1) == n - 1; };
  const auto inner = [&](Index j) { return !top(j); };
  std::vector<Real> ratios;
  for (Index i = 0; i < p.size(); ++i) {
    bool away = top(i);
    for (int d = 0; d < Dim - 1; ++d) away = away && layer(i, d) >= 3 && layer(i, d) <= n - 4;
    if (away) ratios.push_back(ratio(i, s, std::span<const Vec<Dim>>(p.position), inner));
  }
  return ratios;
}

/// The extrapolated Dirichlet value of the top face of a block under the linear field of still water whose
/// surface is l0 / 2 above the top layer's centres (where the fluid of the block ends): inner neighbours are
/// the particles below the top layer. Returns P_i / (rho g l0 / 2) of the top-face particles at least three
/// layers from the sides, the top layer's exact value.
template <int Dim>
std::vector<Real> top_face_ratios(int n, Real jitter) {
  constexpr Real rho_g = 1000 * 9.81;
  const Real surface = n * l0;  // the top layer at (n - 1/2) l0
  std::vector<Real> pressure;
  return over_top_face<Dim>(
      n, jitter, [&](Index i, const Stencil<Dim>& s, std::span<const Vec<Dim>> x, const auto& inner) {
        if (pressure.empty())  // the linear field of still water, once
          for (const auto& xk : x) pressure.push_back(rho_g * (surface - xk[Dim - 1]));
        const Real value = extrapolated_surface_pressure<Dim>(i, s, pressure, 0.5 * l0, inner);
        return value / (rho_g * (surface - x[i][Dim - 1]));
      });
}

TYPED_TEST(FreeSurfaceDetection, ExtrapolatedSurfacePressureIsExactForStillWaterUnderAFlatSurface) {
  constexpr int D = TypeParam::value;
  const auto ratios = top_face_ratios<D>(D == 2 ? 12 : 8, 0.0);
  ASSERT_FALSE(ratios.empty());
  for (Real r : ratios) EXPECT_NEAR(r, 1.0, 1e-9);
}

TYPED_TEST(FreeSurfaceDetection, ExtrapolatedSurfacePressureStaysNearTheFieldOnADisorderedFace) {
  constexpr int D = TypeParam::value;
  const auto ratios = top_face_ratios<D>(D == 2 ? 12 : 8, 0.05);
  ASSERT_FALSE(ratios.empty());
  Real mean = 0;
  for (Real r : ratios) {
    EXPECT_NEAR(r, 1.0, 0.25);
    mean += r / ratios.size();
  }
  EXPECT_NEAR(mean, 1.0, 0.05);
}

TEST(ExtrapolatedSurfacePressure, IsZeroForASplashAndFollowsTheGradient) {
  auto p = test::lattice<2>(4, l0);
  NeighborSearch<2> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<2> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  // particle 0 at the block's lower left corner; its neighbours lie up and to the right of it
  std::vector<Real> rising(p.size()), falling(p.size()), constant(p.size(), 500.0);
  for (Index i = 0; i < p.size(); ++i) {
    rising[i] = 1e4 * (p.position[i][0] + p.position[i][1]);
    falling[i] = -rising[i] + 1e3;
  }
  const auto all = [](Index) { return true; };
  EXPECT_EQ(extrapolated_surface_pressure<2>(0, s, rising, 0.5 * l0, [](Index) { return false; }), 0.0);
  // a field that falls inwards (tension under the surface) gives a negative value, unclipped
  EXPECT_NEAR(extrapolated_surface_pressure<2>(0, s, falling, 0.5 * l0, all),
              -0.5 * l0 * 1e4 * std::sqrt(2.0), 0.5 * l0 * 1e4 * std::sqrt(2.0) * 0.05);
  EXPECT_NEAR(extrapolated_surface_pressure<2>(0, s, constant, 0.5 * l0, all), 0.0, 1e-9);
  // the gradient (1e4, 1e4) Pa/m along the diagonal towards the neighbours' centroid
  EXPECT_NEAR(extrapolated_surface_pressure<2>(0, s, rising, 0.5 * l0, all), 0.5 * l0 * 1e4 * std::sqrt(2.0),
              0.5 * l0 * 1e4 * std::sqrt(2.0) * 0.05);
  // neighbours in a line do not span the plane: no gradient
  EXPECT_EQ(extrapolated_surface_pressure<2>(0, s, rising, 0.5 * l0,
                                             [&](Index j) { return p.position[j][1] < l0; }),
            0.0);
}

/// The hydrostatic Dirichlet value of the top face of a block (inner neighbours: the particles below the top
/// layer) under gravity g, as a fraction of rho |g| l0 / 2, for the top-face particles at least three layers
/// from the sides.
template <int Dim>
std::vector<Real> hydrostatic_top_face_ratios(int n, Real jitter, const Vec<Dim>& g) {
  return over_top_face<Dim>(
      n, jitter, [&](Index i, const Stencil<Dim>& s, std::span<const Vec<Dim>>, const auto& inner) {
        return hydrostatic_surface_pressure<Dim>(i, s, 0.5 * l0, 1000.0, g, inner) /
               (1000.0 * g.norm() * 0.5 * l0);
      });
}

TYPED_TEST(FreeSurfaceDetection, HydrostaticSurfacePressureIsHalfASpacingOfWaterUnderAFlatSurface) {
  constexpr int D = TypeParam::value;
  Vec<D> g = Vec<D>::Zero();
  g[D - 1] = -9.81;
  const auto ratios = hydrostatic_top_face_ratios<D>(D == 2 ? 12 : 8, 0.0, g);
  ASSERT_FALSE(ratios.empty());
  for (Real r : ratios) EXPECT_NEAR(r, 1.0, 1e-12);
  // on a disordered face the normal tilts a little: within a few per cent, never above rho g l0 / 2
  for (Real r : hydrostatic_top_face_ratios<D>(D == 2 ? 12 : 8, 0.05, g)) {
    EXPECT_GT(r, 0.9);
    EXPECT_LE(r, 1.0 + 1e-12);
  }
  // the same face as the underside of water held up by a lid (gravity pointing away from the water): 0
  for (Real r : hydrostatic_top_face_ratios<D>(D == 2 ? 12 : 8, 0.0, Vec<D>(-g))) EXPECT_EQ(r, 0.0);
}

TEST(HydrostaticSurfacePressure, FollowsTheNormalAndIsZeroForASplash) {
  auto p = test::lattice<2>(4, l0);
  NeighborSearch<2> search({2.1 * l0}, {});
  search.update(p, false, true);
  const Stencil<2> s{p.position, search.list(2.1 * l0), Weight(2.1 * l0)};
  const Vec<2> g(0.0, -9.81);
  const auto all = [](Index) { return true; };
  // particle 12 at the block's upper left corner: its neighbours' centroid lies down and to the right, along
  // the diagonal, so P = rho |g| (l0 / 2) cos 45 deg
  ASSERT_NEAR(p.position[12][0], 0.5 * l0, 1e-12);
  ASSERT_NEAR(p.position[12][1], 3.5 * l0, 1e-12);
  EXPECT_NEAR(hydrostatic_surface_pressure<2>(12, s, 0.5 * l0, 1000.0, g, all),
              1000.0 * 9.81 * 0.5 * l0 / std::sqrt(2.0), 1e-9);
  // particle 0 at the lower left corner: the water lies above it, an underside
  EXPECT_EQ(hydrostatic_surface_pressure<2>(0, s, 0.5 * l0, 1000.0, g, all), 0.0);
  // no inner neighbour: a splash
  EXPECT_EQ(hydrostatic_surface_pressure<2>(12, s, 0.5 * l0, 1000.0, g, [](Index) { return false; }), 0.0);
}

}  // namespace
}  // namespace mps
