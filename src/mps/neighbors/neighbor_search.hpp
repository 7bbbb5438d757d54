#pragma once
/// The neighbour search of a run: a cell list and one nested Verlet list for all kernel radii, rebuilt only
/// when the particles have moved far enough to invalidate them, and then shared by every operator until the
/// next rebuild.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_set.hpp"
#include "mps/core/state_archive.hpp"
#include "mps/neighbors/build_neighbor_lists.hpp"
#include "mps/neighbors/cell_list.hpp"
#include "mps/neighbors/neighbor_list.hpp"

namespace mps {

/// Settings of the neighbour search.
struct NeighborSettings {
  Real skin =
      0;  ///< extra search distance [m]; lists stay valid while every particle moves less than skin / 2
};

template <int Dim>
class NeighborSearch {
 public:
  /// Lists for the given kernel radii [m] (duplicates are merged), each searched to radius + skin.
  NeighborSearch(std::vector<Real> kernel_radii, NeighborSettings settings) : settings_(settings) {
    std::sort(kernel_radii.begin(), kernel_radii.end());
    kernel_radii.erase(std::unique(kernel_radii.begin(), kernel_radii.end(),
                                   [](Real a, Real b) { return std::abs(a - b) <= 1e-12 * std::max(a, b); }),
                       kernel_radii.end());
    if (kernel_radii.empty() || kernel_radii.size() > 4) throw std::invalid_argument("1 to 4 kernel radii");
    kernel_radii_ = kernel_radii;
    for (Real r : kernel_radii) list_.radius.push_back(r + settings_.skin);
  }

  /// The list that serves kernel radius r [m] (one of the radii given at construction).
  NeighborView list(Real r) const {
    for (std::size_t k = 0; k < kernel_radii_.size(); ++k)
      if (std::abs(kernel_radii_[k] - r) <= 1e-12 * r) return {list_, static_cast<int>(k)};
    throw std::invalid_argument("no neighbour list for this radius");
  }

  /// Makes the lists valid at the current positions. Rebuilds when a particle has moved more than skin / 2
  /// since the last build (or when forced, or when the active set changed); a rebuild with `allow_reorder`
  /// first renumbers the particles in cell order, so that neighbours sit close in memory. Returns true if it
  /// rebuilt.
  bool update(ParticleSet<Dim>& p, bool allow_reorder, bool force = false) {
    const Index n = p.n_active();
    if (!force && n == static_cast<Index>(reference_.size()) && !moved_beyond_skin(p)) return false;
    std::span<const Vec<Dim>> x(p.position.data(), static_cast<std::size_t>(n));
    cells_.build(x, cell_size());
    if (allow_reorder) {
      p.permute_active(cells_.sorted());
      cells_.renumber_in_sorted_order();
    }
    const auto* kind = p.kind.data();
    build_neighbor_lists<Dim>(
        cells_, x, [kind](Index i) { return kind[i] != ParticleKind::dummy; }, list_, !allow_reorder);
    reference_.resize(n);
    parallel_for(n, [&](Index i) { reference_[i] = p.position[i]; });
    ++n_builds_;
    return true;
  }

  /// Writes what the lists were built from: the positions of the last build and the build count
  /// (checkpoints).
  void save_state(StateWriter& w) const {
    w.section("neighbours");
    w.put_vector(reference_);
    w.put<Index>(n_builds_);
  }

  /// Reads what save_state wrote and builds the lists again from those positions, for the particles `p`
  /// in the order they have now (as loaded from the same checkpoint). The lists are the same as those of the
  /// run that wrote it: each row holds the neighbours within each radius in increasing index order, whatever
  /// the order the cells are visited in, and the cells are those of the same positions.
  void load_state(StateReader& r, const ParticleSet<Dim>& p) {
    r.section("neighbours");
    r.get_vector(reference_);
    r.get(n_builds_);
    if (static_cast<Index>(reference_.size()) != p.n_active())
      throw StateError("the checkpoint's neighbour lists are not those of its particles");
    std::span<const Vec<Dim>> x(reference_.data(), reference_.size());
    cells_.build(x, cell_size());
    const auto* kind = p.kind.data();
    build_neighbor_lists<Dim>(
        cells_, x, [kind](Index i) { return kind[i] != ParticleKind::dummy; }, list_, true);
  }

  /// The cell list of the last build (cells of the largest search radius).
  const CellList<Dim>& cells() const { return cells_; }
  /// How many times the lists were built.
  Index n_builds() const { return n_builds_; }
  /// Largest displacement a particle may have made since the last build before a query needs that margin [m].
  Real drift_allowance() const { return settings_.skin / 2; }

 private:
  /// Cells of a third of the largest radius in 2D: the 7 x 7 cells around a particle hold 40% fewer
  /// candidates than 3 x 3 cells of the full radius, and the sweeps ran 2.8 times faster
  /// (docs/performance.md); a half in 3D, where more and smaller cells cost more per query (not yet
  /// measured).
  Real cell_size() const { return list_.radius.back() / (Dim == 2 ? 3 : 2); }

  bool moved_beyond_skin(const ParticleSet<Dim>& p) const {
    const Real limit2 = settings_.skin * settings_.skin / 4;
    const Real worst = parallel_max<Real>(
        p.n_active(), Real(0), [&](Index i) { return (p.position[i] - reference_[i]).squaredNorm(); });
    return !(worst <= limit2);  // also true for non-finite positions
  }

  NeighborSettings settings_;
  std::vector<Real> kernel_radii_;
  NeighborList list_;
  CellList<Dim> cells_;
  std::vector<Vec<Dim>> reference_;
  Index n_builds_ = 0;
};

}  // namespace mps
