#pragma once
/// The free surface's height over a horizontal position, as a wave gauge reads it from particles: the fluid
/// particles within a half width of the position (horizontally), sorted by height; the top of the stack that
/// rises from the lowest of them without a gap over `max_gap` (a splash above a gap is not the surface), plus
/// half a particle spacing (the particle's own share of the column). Shared by the water-level gauges
/// (sensors.hpp) and the active absorption at a piston (moving_walls.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mps/core/particle_set.hpp"

namespace mps {

/// The surface's height [m] over `at` (its vertical component not used), or NaN when no fluid particle is
/// within `half_width` of it. `heights` is work space.
template <int Dim>
Real surface_height(const ParticleSet<Dim>& p, const Vec<Dim>& at, Real half_width, Real max_gap, Real l0,
                    std::vector<Real>& heights) {
  heights.clear();
  for (Index i = 0; i < p.n_active(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    Real d2 = 0;
    for (int d = 0; d < Dim - 1; ++d) d2 += (p.position[i][d] - at[d]) * (p.position[i][d] - at[d]);
    if (d2 <= half_width * half_width) heights.push_back(p.position[i][Dim - 1]);
  }
  if (heights.empty()) return std::numeric_limits<Real>::quiet_NaN();
  std::sort(heights.begin(), heights.end());
  Real top = heights.front();
  for (std::size_t k = 1; k < heights.size() && heights[k] - top <= max_gap; ++k) top = heights[k];
  return top + l0 / 2;
}

}  // namespace mps
