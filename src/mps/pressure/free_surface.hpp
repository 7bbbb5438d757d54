#pragma once
/// Free-surface detection: the number-density test, optionally refined by NPCD (Tsukamoto et al. 2016).
#include <span>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_kind.hpp"
#include "mps/operators/point_operators.hpp"

namespace mps {

/// How free-surface particles are found.
enum class FreeSurfaceMethod {
  number_density,  ///< n*_i < beta n0
  npcd,            ///< candidates of the number-density test taken back as inner when their neighbourhood
                   ///< centroid deviation is small (Tsukamoto et al. 2016)
};

struct FreeSurfaceSettings {
  FreeSurfaceMethod method = FreeSurfaceMethod::npcd;
  /// Candidate when n*_i < beta n0 [-].
  Real beta = 0.97;
  /// NPCD: a candidate is taken back as inner when its centroid deviation is below delta l0 [-] ...
  Real npcd_delta = 0.2;
  /// ... it has at least this many neighbours within the number-density radius (a full 2D lattice has 12
  /// within 2.1 l0, a particle of a flat surface 8) ...
  Index npcd_min_neighbors = 8;
  /// ... and its number density is at least this fraction of n0 [-].
  Real npcd_min_density = 0.9;
};

/// Free-surface test of one particle that carries pressure. NPCD refines fluid particles only: the
/// neighbourhood of a wall particle is one-sided by construction (dummies behind it), so above the water line
/// its centroid can look balanced between dummies and fluid, and taking it back as inner would give it a
/// strongly negative pressure that pulls the fluid up the wall. Wall particles keep the number-density test.
template <int Dim>
bool is_free_surface(Index i, ParticleKind kind, const Stencil<Dim>& s, std::span<const Real> number_density,
                     Real n0, Real l0, const FreeSurfaceSettings& fs) {
  if (!(number_density[i] < fs.beta * n0)) return false;
  if (fs.method == FreeSurfaceMethod::number_density || kind != ParticleKind::fluid) return true;
  if (number_density[i] < fs.npcd_min_density * n0) return true;
  const CentroidDeviation c = centroid_deviation_at(i, s);
  return !(c.neighbors >= fs.npcd_min_neighbors && c.deviation < fs.npcd_delta * l0);
}

/// Marks the free surface among the first `n` particles (dummies are never marked); returns how many are
/// marked.
template <int Dim>
Index detect_free_surface(Index n, std::span<const ParticleKind> kind, const Stencil<Dim>& s,
                          std::span<const Real> number_density, Real n0, Real l0,
                          const FreeSurfaceSettings& fs, std::span<std::uint8_t> flags) {
  return parallel_sum<Index>(n, [&](Index i) -> Index {
    const bool surface =
        carries_pressure(kind[i]) && is_free_surface(i, kind[i], s, number_density, n0, l0, fs);
    flags[i] = surface ? 1 : 0;
    return surface ? 1 : 0;
  });
}

}  // namespace mps
