#include "mps/cases/wall_motion_check.hpp"

#include <cmath>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>

namespace mps {

namespace {

/// The particles of the fixed walls in a hash grid of cells of side `cell`: the nearest one to a point.
class FixedWallGrid {
 public:
  FixedWallGrid(Real cell) : cell_(cell) {}
  void add(const Vec<2>& x, std::int32_t group) {
    grid_[key(cell_of(x[0]), cell_of(x[1]))].push_back(static_cast<Index>(points_.size()));
    points_.push_back(x);
    groups_.push_back(group);
  }
  /// The squared distance to the nearest point within one cell's reach, and its group (-1 if none).
  std::pair<Real, std::int32_t> nearest(const Vec<2>& x) const {
    Real best = std::numeric_limits<Real>::infinity();
    std::int32_t group = -1;
    const long cx = cell_of(x[0]), cy = cell_of(x[1]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = grid_.find(key(cx + dx, cy + dy));
        if (it == grid_.end()) continue;
        for (Index k : it->second) {
          const Real d2 = (points_[k] - x).squaredNorm();
          if (d2 < best) best = d2, group = groups_[k];
        }
      }
    return {best, group};
  }

 private:
  long cell_of(Real v) const { return static_cast<long>(std::floor(v / cell_)); }
  static long long key(long a, long b) { return (static_cast<long long>(a) << 32) ^ (b & 0xffffffffLL); }
  Real cell_;
  std::vector<Vec<2>> points_;
  std::vector<std::int32_t> groups_;
  std::unordered_map<long long, std::vector<Index>> grid_;
};

}  // namespace

std::vector<InputProblem> check_wall_motions(const ParticleSet<2>& p, std::span<const Wall<2>> walls,
                                             Real end, Real l0, int samples) {
  std::vector<InputProblem> problems;
  const auto is_wall = [&](Index i) {
    return p.kind[i] == ParticleKind::wall || p.kind[i] == ParticleKind::dummy;
  };
  const auto moving = [&](Index i) {
    const auto g = p.group[i];
    return is_wall(i) && g >= 0 && g < static_cast<std::int32_t>(walls.size()) && walls[g].motion.has_value();
  };
  FixedWallGrid fixed(1.5 * l0);
  for (Index i = 0; i < p.size(); ++i)
    if (is_wall(i) && !moving(i)) fixed.add(p.position[i], p.group[i]);
  const auto label_of = [&](std::int32_t g) {
    return g >= 0 && g < static_cast<std::int32_t>(walls.size()) ? walls[g].label()
                                                                 : std::string("another wall");
  };
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!walls[w].motion) continue;
    const auto& motion = *walls[w].motion;
    const std::string key = walls[w].key + ".motion";
    std::vector<Index> mine, resting;
    for (Index i = 0; i < p.size(); ++i) {
      if (!moving(i) || p.group[i] != static_cast<std::int32_t>(w)) continue;
      mine.push_back(i);
      // a translating wall slides on what it rests on; a rotating one only turns about its hinge
      if (motion.kind == WallMotion<2>::Kind::translation &&
          fixed.nearest(p.position[i]).first <= 2.25 * l0 * l0)
        resting.push_back(i);
    }
    Real start = 0;
    for (Index i : mine)
      start = std::max(start, (motion.place(p.position[i], 0).first - p.position[i]).norm());
    if (start > 0.1 * l0) {
      problems.push_back(
          {key, fmt::format("at t = 0 it moves the wall {:.3g} l0 from where it is built: a wave maker "
                            "starts from rest (a phase or a ramp brings it there)",
                            start / l0)});
      continue;
    }
    bool met = false, left = false;
    for (int s = 0; s <= samples && !(met && left); ++s) {
      const Real t = end * s / samples;
      for (Index i : mine) {
        const Vec<2> x = motion.place(p.position[i], t).first;
        const auto [d2, group] = fixed.nearest(x);
        if (!met && d2 < 0.25 * l0 * l0) {
          problems.push_back(
              {key, fmt::format("the wall meets wall {} at t = {:.4g} s (a particle of each within "
                                "{:.2g} l0, at ({:.4g}, {:.4g}) m): its stroke is too long for the tank",
                                label_of(group), t, std::sqrt(d2) / l0, x[0], x[1])});
          met = true;
        }
      }
      for (Index i : resting) {
        if (left) break;
        const Vec<2> x = motion.place(p.position[i], t).first;
        if (fixed.nearest(x).first > 2.25 * l0 * l0) {
          problems.push_back(
              {key, fmt::format("the wall leaves the wall it rests on at t = {:.4g} s (its particle "
                                "at ({:.4g}, {:.4g}) m has no particle of another wall within 1.5 l0): "
                                "extend the floor under its whole stroke",
                                t, x[0], x[1])});
          left = true;
        }
      }
    }
  }
  return problems;
}

}  // namespace mps
