#pragma once
/// Before a run: the prescribed motions of the walls must keep each moving wall clear of the other walls and
/// on the walls it slides on (a piston on its floor), from t = 0 to the end of the run.
#include <span>
#include <vector>

#include "mps/boundary/wall.hpp"
#include "mps/core/error.hpp"
#include "mps/core/particle_set.hpp"

namespace mps {

/// The problems of the moving walls of a case (keys "geometry.wall[k].motion"), from the particles as built
/// (a wall's index is its particles' group) over [0, end] [s], at `samples` times:
/// - at t = 0 the wall must be where it was built (within 0.1 l0): a wave maker starts from rest;
/// - no particle of a moving wall may come closer than 0.5 l0 to a particle of another wall;
/// - a particle of a translating wall that has a particle of another wall within 1.5 l0 as built (it rests on
///   it: a piston's bottom on its floor) must keep one within 1.5 l0 (the floor must reach as far as the
///   stroke).
std::vector<InputProblem> check_wall_motions(const ParticleSet<2>& p, std::span<const Wall<2>> walls,
                                             Real end, Real l0, int samples = 2000);

}  // namespace mps
