// Particle shifting: nothing moves on a regular lattice, a displaced particle is sent back towards its
// lattice site, surface particles stay, and particles next to the surface move only along it.
#include <gtest/gtest.h>

#include "../lattice.hpp"
#include "mps/operators/particle_shifting.hpp"
#include "mps/operators/reference_values.hpp"

namespace mps {
namespace {

constexpr Real l0 = 0.01, re = 2.1 * l0;

struct Block {
  ParticleSet<2> p;
  NeighborSearch<2> search{{re}, {}};
  Real n0 = lattice_reference<2>(re, l0).n0;
  ShiftingSettings settings{0.05, 0.1};

  explicit Block(int n) : p(test::lattice<2>(n, l0)) {}
  Vec<2> shift(Index i) {
    search.update(p, false, true);
    const Stencil<2> s{p.position, search.list(re), Weight(re)};
    return shift_at<2>(i, s, p.kind, p.free_surface, n0, l0, settings);
  }
};

TEST(ParticleShifting, NothingMovesInTheInteriorOfARegularLattice) {
  Block b(12);
  for (Index i = 0; i < b.p.size(); ++i) {
    if (!test::interior(b.p, i, 12, l0, 2.2 * l0)) continue;
    EXPECT_LT(b.shift(i).norm(), 1e-15);
  }
}

TEST(ParticleShifting, ADisplacedParticleIsSentBackTowardsItsSite) {
  Block b(12);
  const Index c = test::central_particle(b.p);
  const Vec<2> site = b.p.position[c];
  const Vec<2> offset(0.1 * l0, -0.05 * l0);
  b.p.position[c] += offset;
  const Vec<2> dr = b.shift(c);
  EXPECT_LT(dr.dot(offset), 0);         // back towards the site
  EXPECT_LT(dr.norm(), offset.norm());  // without overshooting it
  EXPECT_LT((b.p.position[c] + dr - site).norm(), offset.norm());
}

TEST(ParticleShifting, TheShiftIsLimited) {
  Block b(12);
  const Index c = test::central_particle(b.p);
  b.p.position[c] += Vec<2>(0.45 * l0, 0);
  b.settings.coefficient = 10;
  EXPECT_NEAR(b.shift(c).norm(), b.settings.limit * l0, 1e-15);
}

TEST(ParticleShifting, SurfaceParticlesStayAndTheirNeighboursMoveAlongTheSurface) {
  const int n = 12;
  Block b(n);
  // the top row is the free surface; the row below it is displaced sideways and up
  Index below = -1;
  for (Index i = 0; i < b.p.size(); ++i) {
    const Real y = b.p.position[i].y();
    if (y > (n - 1) * l0) b.p.free_surface[i] = 1;
    if (std::abs(y - (n - 1.5) * l0) < 1e-9 && std::abs(b.p.position[i].x() - 6.5 * l0) < 1e-9) below = i;
  }
  ASSERT_GE(below, 0);
  b.p.position[below] += Vec<2>(0.1 * l0, 0.1 * l0);
  for (Index i = 0; i < b.p.size(); ++i) {
    if (!b.p.free_surface[i]) continue;
    EXPECT_EQ(b.shift(i), Vec<2>::Zero());
  }
  const Vec<2> dr = b.shift(below);
  EXPECT_LT(dr.x(), 0);                                 // back along the surface
  EXPECT_LT(std::abs(dr.y()), 0.1 * std::abs(dr.x()));  // across it only by the tilt of its normal
}

TEST(ParticleShifting, OnlyFluidMoves) {
  Block b(12);
  const Index c = test::central_particle(b.p);
  b.p.position[c] += Vec<2>(0.1 * l0, 0);
  b.p.kind[c] = ParticleKind::wall;
  EXPECT_EQ(b.shift(c), Vec<2>::Zero());
}

}  // namespace
}  // namespace mps
