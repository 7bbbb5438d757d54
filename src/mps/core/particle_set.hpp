#pragma once
/// Particle storage as a structure of arrays, templated on the dimension.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <span>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_kind.hpp"
#include "mps/core/state_archive.hpp"
#include "mps/core/types.hpp"

namespace mps {

/// The state of every particle of a run, one array per quantity (structure of arrays).
///
/// Particles [0, n_active()) take part in the simulation; particles that left the domain are moved behind
/// them, keep their last state and are no longer computed (they are counted, never dropped). Every
/// per-particle array is permuted together by `permute_active` (the neighbour search sorts particles by cell
/// for memory locality), so `id` is the only stable name of a particle.
template <int Dim>
class ParticleSet {
 public:
  std::vector<Vec<Dim>> position;          ///< [m]
  std::vector<Vec<Dim>> velocity;          ///< [m/s]
  std::vector<Real> pressure;              ///< [Pa]; also the warm start of the next pressure solve
  std::vector<Real> number_density;        ///< particle number density at the last evaluation [-]
  std::vector<ParticleKind> kind;          ///< fluid, wall, dummy or rigid
  std::vector<std::uint8_t> free_surface;  ///< 1 where the last free-surface test marked the particle
  std::vector<std::uint32_t> id;           ///< creation index, stable under reordering
  std::vector<std::int32_t> group;  ///< index of the case object (fluid block, wall, body) it belongs to

  /// Appends a particle at rest; returns its index.
  Index add(const Vec<Dim>& x, ParticleKind k, std::int32_t group_index = 0) {
    position.push_back(x);
    velocity.push_back(Vec<Dim>::Zero());
    pressure.push_back(0);
    number_density.push_back(0);
    kind.push_back(k);
    free_surface.push_back(0);
    id.push_back(static_cast<std::uint32_t>(id.size()));
    group.push_back(group_index);
    n_active_ = size();
    return n_active_ - 1;
  }

  /// Releases the capacity that growing by `add` left over (up to half of every array).
  void shrink_to_fit() {
    position.shrink_to_fit();
    velocity.shrink_to_fit();
    pressure.shrink_to_fit();
    number_density.shrink_to_fit();
    kind.shrink_to_fit();
    free_surface.shrink_to_fit();
    id.shrink_to_fit();
    group.shrink_to_fit();
  }

  /// All particles, active and lost.
  Index size() const { return static_cast<Index>(position.size()); }
  /// Particles taking part in the simulation: indices [0, n_active()).
  Index n_active() const { return n_active_; }
  /// Particles that left the domain.
  Index n_lost() const { return size() - n_active_; }

  /// Number of active particles of kind `k`.
  Index count(ParticleKind k) const {
    return static_cast<Index>(std::count(kind.begin(), kind.begin() + n_active_, k));
  }

  /// Reorders the active particles: new particle i is old particle order[i] (order is a permutation of [0,
  /// n_active)).
  void permute_active(std::span<const Index> order) {
    assert(static_cast<Index>(order.size()) == n_active_);
    permute(position, order);
    permute(velocity, order);
    permute(pressure, order);
    permute(number_density, order);
    permute(kind, order);
    permute(free_surface, order);
    permute(id, order);
    permute(group, order);
  }

  /// Writes every array, in the current order, and the active count (checkpoints).
  void save_state(StateWriter& w) const {
    w.section("particles");
    w.put_vector(position);
    w.put_vector(velocity);
    w.put_vector(pressure);
    w.put_vector(number_density);
    w.put_vector(kind);
    w.put_vector(free_surface);
    w.put_vector(id);
    w.put_vector(group);
    w.put<Index>(n_active_);
  }

  /// Reads what save_state wrote; the set must be that of the same case (the same particles, in any order).
  void load_state(StateReader& r) {
    r.section("particles");
    const Index n = size();
    r.get_vector(position);
    r.get_vector(velocity);
    r.get_vector(pressure);
    r.get_vector(number_density);
    r.get_vector(kind);
    r.get_vector(free_surface);
    r.get_vector(id);
    r.get_vector(group);
    r.get(n_active_);
    const auto same = [n](std::size_t k) { return static_cast<Index>(k) == n; };
    if (!same(position.size()) || !same(velocity.size()) || !same(pressure.size()) ||
        !same(number_density.size()) || !same(kind.size()) || !same(free_surface.size()) ||
        !same(id.size()) || !same(group.size()) || n_active_ < 0 || n_active_ > n)
      throw StateError("the checkpoint holds another number of particles than the case builds");
  }

  /// Moves the active particles for which `leaves(i)` holds behind the active range; returns how many left.
  template <class Pred>
  Index retire_if(Pred&& leaves) {
    // tested in parallel first: on most steps nothing leaves
    if (parallel_sum<Index>(n_active_, [&](Index i) { return leaves(i) ? Index(1) : Index(0); }) == 0)
      return 0;
    std::vector<Index> order;
    order.reserve(n_active_);
    for (Index i = 0; i < n_active_; ++i)
      if (!leaves(i)) order.push_back(i);
    const Index kept = static_cast<Index>(order.size());
    if (kept == n_active_) return 0;
    for (Index i = 0; i < n_active_; ++i)
      if (leaves(i)) order.push_back(i);
    permute_active(order);
    for (Index i = kept; i < n_active_; ++i) {
      velocity[i].setZero();
      free_surface[i] = 0;
    }
    const Index left = n_active_ - kept;
    n_active_ = kept;
    return left;
  }

 private:
  template <class T>
  static void permute(std::vector<T>& values, std::span<const Index> order) {
    std::vector<T> reordered(order.size());
    parallel_for(static_cast<Index>(order.size()), [&](Index i) { reordered[i] = values[order[i]]; });
    parallel_for(static_cast<Index>(order.size()), [&](Index i) { values[i] = reordered[i]; });
  }

  Index n_active_ = 0;
};

}  // namespace mps
