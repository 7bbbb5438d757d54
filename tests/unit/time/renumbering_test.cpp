// The step's renumbering of the particles after the prediction: its per-particle state follows the particles.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mps/cases/geometry.hpp"
#include "mps/time/semi_implicit_step.hpp"

namespace mps {
namespace {

/// Pressure by particle id after `steps` steps of a small dam break with a divergence-free source term (its
/// start density n^t is the step's own per-particle array), and the renumberings the step made.
struct Outcome {
  std::vector<Real> pressure;
  Index renumberings = 0, builds = 0;
};

Outcome dam_break(Real renumber_drift, Real renumber_growth, int steps) {
  const Real l0 = 0.01;
  Geometry g;
  g.walls.push_back(box_wall({0, 0}, {0.8, 0.4}, true, 1, 2));
  g.fluid.push_back({{0, 0}, {0.2, 0.3}});
  ParticleSet<2> p = build_particles(g, l0);
  StepSettings<2> s;
  s.dt = 1e-3;
  s.spacing = l0;
  s.gravity = Vec<2>(0, -9.81);
  s.source.density_term = DensityTerm::proposed;
  s.source.divergence_free = true;
  s.solver.tolerance = 1e-12;
  s.renumber_drift = renumber_drift;
  s.renumber_bandwidth_growth = renumber_growth;
  SemiImplicitStep<2> step(s);
  step.initialize(p);
  StageTimer timer;
  for (int k = 0; k < steps; ++k) step.advance(p, StepForcing{}, timer);
  Outcome out;
  out.pressure.resize(p.size());
  for (Index i = 0; i < p.size(); ++i) out.pressure[p.id[i]] = p.pressure[i];
  out.renumberings = step.neighbors().n_renumberings();
  out.builds = step.neighbors().n_builds();
  return out;
}

TEST(SemiImplicitStep, RenumberingAfterThePredictionKeepsTheResults) {
  constexpr Real never = std::numeric_limits<Real>::infinity();
  const Outcome kept = dam_break(never, never, 60), renumbered = dam_break(0, 0, 60);
  // the second run renumbered at (nearly) every rebuild, the first only at the start of steps
  EXPECT_GT(renumbered.renumberings, kept.renumberings + 10);
  EXPECT_GT(renumbered.builds, 15);
  // the same flow up to rounding: a start density left in the old order would scramble the DF source term
  Real scale = 0, diff = 0;
  for (std::size_t i = 0; i < kept.pressure.size(); ++i) {
    scale = std::max(scale, std::abs(kept.pressure[i]));
    diff = std::max(diff, std::abs(kept.pressure[i] - renumbered.pressure[i]));
  }
  EXPECT_GT(scale, 100.0);
  EXPECT_LT(diff, 1e-9 * scale) << diff << " of " << scale;
}

}  // namespace
}  // namespace mps
