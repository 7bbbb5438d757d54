// The close-approach collision model: approaching pairs lose their approach (with restitution), separating
// ones keep their velocities, and a wall particle's velocity (a moving wall) enters the relative velocity.
#include "mps/boundary/collision.hpp"

#include <gtest/gtest.h>

#include "mps/neighbors/neighbor_search.hpp"

namespace mps {
namespace {

constexpr Real l0 = 0.01;

struct Pair {
  ParticleSet<2> p;
  NeighborSearch<2> search{{2.1 * l0}, {}};
  CollisionScratch<2> scratch;
  Index collide(Real distance = 0.8, Real restitution = 0.2, int passes = 1) {
    search.update(p, false, true);
    return apply_collisions<2>(p.n_active(), std::span<Vec<2>>(p.position.data(), p.n_active()),
                               std::span<Vec<2>>(p.velocity.data(), p.n_active()), p.kind,
                               search.list(2.1 * l0), distance * l0, restitution, 1e-3, passes, scratch);
  }
};

TEST(Collision, AnApproachingFluidPairLosesItsApproachAndKeepsItsMomentum) {
  Pair s;
  s.p.add({0, 0}, ParticleKind::fluid);
  s.p.add({0.7 * l0, 0}, ParticleKind::fluid);
  s.p.velocity[0] = {1.0, 0.3};
  s.p.velocity[1] = {-1.0, 0.0};
  EXPECT_EQ(s.collide(), 2);                                               // seen from each side
  EXPECT_NEAR(s.p.velocity[1][0] - s.p.velocity[0][0], 0.2 * 2.0, 1e-12);  // -e times the approach of -2 m/s
  EXPECT_NEAR(s.p.velocity[0][0] + s.p.velocity[1][0], 0.0, 1e-12);        // momentum along the normal
  EXPECT_NEAR(s.p.velocity[0][1], 0.3, 1e-12);                             // tangential velocity kept
}

TEST(Collision, SeparatingOrDistantPairsAreLeftAlone) {
  Pair s;
  s.p.add({0, 0}, ParticleKind::fluid);
  s.p.add({0.7 * l0, 0}, ParticleKind::fluid);
  s.p.velocity[0] = {-1.0, 0};
  s.p.velocity[1] = {1.0, 0};
  EXPECT_EQ(s.collide(), 0);
  s.p.position[1] = {0.9 * l0, 0};
  s.p.velocity[0] = {1.0, 0};
  s.p.velocity[1] = {-1.0, 0};
  EXPECT_EQ(s.collide(), 0);  // beyond 0.8 l0
}

TEST(Collision, AWallParticleIsHeldAndAMovingOneCarriesItsVelocity) {
  Pair s;
  s.p.add({0, 0}, ParticleKind::fluid);
  s.p.add({0.7 * l0, 0}, ParticleKind::wall);
  s.p.velocity[0] = {1.0, 0};
  EXPECT_EQ(s.collide(), 1);
  EXPECT_NEAR(s.p.velocity[0][0], -0.2, 1e-12);  // bounced with restitution 0.2
  EXPECT_EQ(s.p.velocity[1], Vec<2>::Zero());    // the wall is not moved by it
  // a piston particle moving at 0.5 m/s into fluid at rest pushes it to (1 + e) 0.5 m/s
  s.p.velocity[0] = {0, 0};
  s.p.velocity[1] = {-0.5, 0};
  s.p.position[0] = {0, 0};
  s.p.position[1] = {0.7 * l0, 0};
  EXPECT_EQ(s.collide(), 1);
  EXPECT_NEAR(s.p.velocity[0][0], -0.6, 1e-12);
}

TEST(Collision, LaterPassesStopAParticlePushedIntoAWallByItsNeighbour) {
  // wall | A at rest | B coming at 1 m/s: one Jacobi pass resolves A-B alone and sends A into the wall (at a
  // moving piston's foot this pushed fluid into the floor); later passes resolve what the first one left
  const auto run = [](int passes) {
    Pair s;
    s.p.add({0, 0}, ParticleKind::wall);
    s.p.add({0.7 * l0, 0}, ParticleKind::fluid);
    s.p.add({1.4 * l0, 0}, ParticleKind::fluid);
    s.p.velocity[2] = {-1.0, 0};
    s.collide(0.8, 0.2, passes);
    return std::pair{s.p.velocity[1][0], s.p.velocity[2][0] - s.p.velocity[1][0]};
  };
  EXPECT_NEAR(run(1).first, -0.6, 1e-12);  // into the wall
  const auto [a, b_minus_a] = run(20);
  EXPECT_GE(a, -1e-12);          // not into the wall any more
  EXPECT_GE(b_minus_a, -1e-12);  // and B does not approach A
}

}  // namespace
}  // namespace mps
