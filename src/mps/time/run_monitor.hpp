#pragma once
/// The checks a run makes after every step, and what they tell the user when something goes wrong: the
/// fastest fluid particle against the speed bound, fluid particles that cross a wall's surface into the
/// solid, and how the particles that leave the domain left it.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mps/core/particle_set.hpp"
#include "mps/core/state_archive.hpp"
#include "mps/time/run_settings.hpp"

namespace mps {

/// One particle at one moment of the run: what the checks report.
struct ParticleEvent {
  Index step = -1;                 ///< -1: it never happened
  Real time = 0;                   ///< [s]
  std::uint32_t particle = 0;      ///< id
  std::array<Real, 3> position{};  ///< [m] (unused components 0)
  Real speed = 0;                  ///< [m/s]
  std::string where;               ///< the nearest wall and the nearest particle, in words

  bool happened() const { return step >= 0; }
};

/// What the checks of a run found (summary.json `checks`).
struct RunChecks {
  Real speed_bound = 0;            ///< [m/s]
  Real max_speed = 0;              ///< [m/s]
  ParticleEvent fastest;           ///< the fastest fluid particle of the run
  ParticleEvent over_bound;        ///< the first fluid particle faster than the speed bound
  Index wall_entries = 0;          ///< times a fluid particle crossed a wall's surface into the solid
  ParticleEvent first_wall_entry;  ///< the first of them
  Index lost_through_walls = 0;    ///< lost particles that had crossed into a wall and not come back
  Index lost_past_walls = 0;       ///< the others: over the top of the walls or past their ends
  ParticleEvent first_lost;        ///< the first particle lost, and how it left (`where`)
};

/// Runs the checks of one run; it keeps each fluid particle's position at the end of the last step (by id),
/// so that a crossing of a wall surface is seen whatever the speed.
template <int Dim>
class RunMonitor {
 public:
  RunMonitor(const RunSettings<Dim>& settings, const ParticleSet<Dim>& p);

  /// After a step that ended at time t: the fastest fluid particle and the wall crossings. Returns the
  /// warnings to show (each kind once per run); throws SimulationError when a fluid particle is faster than
  /// domain.max_speed.
  std::vector<std::string> after_step(Index step, Real t, const ParticleSet<Dim>& p);

  /// Before the active particles for which `leaving(i)` holds are retired: records how they left. Returns
  /// how many leave.
  Index before_loss(Index step, Real t, const ParticleSet<Dim>& p, const std::function<bool(Index)>& leaving);

  /// The first lost particle in words, for the failure message ("" when none was lost).
  std::string first_loss() const;

  const RunChecks& checks() const { return checks_; }

  /// What the checks carry from step to step (checkpoints).
  void save_state(StateWriter& w) const;
  void load_state(StateReader& r);

 private:
  ParticleEvent event(Index step, Real t, const ParticleSet<Dim>& p, Index i) const;
  /// Particle i's position, the nearest wall and the nearest particle, now or at the end of the last step.
  std::string surroundings(const ParticleSet<Dim>& p, Index i, bool a_step_earlier) const;
  /// Its surroundings now, whether it is on the free surface and whether it is inside a wall.
  std::string where(const ParticleSet<Dim>& p, Index i) const;
  /// The same, and its surroundings a step earlier (for a particle that was just thrown).
  std::string where_from(const ParticleSet<Dim>& p, Index i) const;
  std::string collision_hint() const;

  const RunSettings<Dim>& settings_;
  std::vector<Vec<Dim>> last_position_;     ///< by particle id
  std::vector<std::int32_t> entered_wall_;  ///< by particle id: the wall it crossed into, -1 if none
  std::vector<std::int32_t> crossed_;  ///< per active particle of the current step: wall, -1, or -2 (out)
  Real time_ = 0;                      ///< of the step being checked [s]
  Real last_time_ = 0;                 ///< of the positions in last_position_ [s]
  RunChecks checks_;
};

extern template class RunMonitor<2>;
extern template class RunMonitor<3>;

}  // namespace mps
