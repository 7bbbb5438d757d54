#pragma once
/// The run loop: steps, checks, sensors, snapshots and statistics, reporting to an observer.
#include <atomic>
#include <chrono>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mps/core/particle_set.hpp"
#include "mps/core/stage_timer.hpp"
#include "mps/time/run_monitor.hpp"
#include "mps/time/run_settings.hpp"
#include "mps/time/semi_implicit_step.hpp"

namespace mps {

/// Where a run is, for progress reports.
struct Progress {
  Index step = 0;
  Index first_step = 0;  ///< the step this session of the run started after (0, or where it resumed)
  Index total_steps = 0;
  Real time = 0;             ///< simulated [s]
  Real end = 0;              ///< [s]
  double wall_seconds = 0;   ///< since the first step of this session
  Index ppe_iterations = 0;  ///< of the last solve
  Index particles_lost = 0;
};

/// Statistics of a finished (or stopped) run.
struct RunResult {
  std::string status = "completed";  ///< "completed", "interrupted" or "failed"
  std::string reason;                ///< why it stopped, when it did not complete
  Index steps = 0;
  Real end_time = 0;        ///< simulated time reached [s]
  double wall_seconds = 0;  ///< of the time loop (of every session of a resumed run)
  Index checkpoints = 0;    ///< written by this session
  Index resumed_at = -1;    ///< the step this session resumed after (-1: it started at t = 0)
  StageTimer stages;
  Index particles = 0;  ///< all particles at the start
  Index particles_lost = 0;
  Index snapshots = 0;
  RunChecks
      checks;  ///< the fastest fluid particle, the speed warning, wall crossings, how particles were lost
  // pressure solves
  double mean_iterations = 0;
  Index max_iterations = 0;
  Real max_relative_residual = 0;
  double mean_unknowns = 0;
  // the coarse level of the two-level solver (zeros for the other solvers)
  Index coarse_solves = 0;  ///< solves that used it
  double mean_coarse_aggregates = 0;
  Index coarse_factorisations = 0;
  Index max_coarse_factor_entries = 0;
  Index split_coarse_solves = 0;  ///< solves whose coarse triangular solves ran as two halves
  double mean_surface_particles = 0;
  Index list_builds = 0;
  long long collisions = 0;
  double mean_gradient_fallbacks = 0;
  Index max_gradient_fallbacks = 0;
  /// each thread's share of the timed particle-loop work, weighted by time (empty on one thread or with equal
  /// shares)
  std::vector<double> thread_shares;
  /// the thread governor (adaptive_threads): trials of the other thread count, switches, steps on one thread
  long long thread_trials = 0, thread_switches = 0, steps_on_one_thread = 0;
  bool chose_one_thread = false;  ///< the governor chose one thread at some time (a busy machine)
};

/// Receives what a run produces. Every method has a default that does nothing.
template <int Dim>
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// The run is about to take its first step after `first_step` (0, or the step it resumes after): the state
  /// is in place (a checkpoint that cannot be read has been refused before this).
  virtual void on_start(Index /*first_step*/) {}
  /// A particle snapshot (number counts from 0).
  virtual void on_snapshot(Index /*number*/, Real /*t*/, const ParticleSet<Dim>& /*p*/) {}
  /// One sample of every sensor, in the order of the settings.
  virtual void on_sample(Real /*t*/, std::span<const Real> /*values*/) {}
  virtual void on_progress(const Progress& /*progress*/) {}
  /// What step `step` (ending at time t) did: pressure-solve iterations and residual, unknowns, surface, ...
  virtual void on_step(Index /*step*/, Real /*t*/, const StepReport& /*report*/) {}
  /// Something the user should know (particles lost, settling finished).
  virtual void on_event(std::string_view /*message*/) {}
  /// Something that may end the run if it goes on (a particle faster than the speed bound, one inside a
  /// wall).
  virtual void on_warning(std::string_view /*message*/) {}
  /// A checkpoint after step `step` (time t): `state` is everything the run loop needs to go on from there
  /// (run_simulation's `resume`); the observer adds its own and writes it, or throws std::runtime_error.
  virtual void on_checkpoint(Index /*step*/, Real /*t*/, const std::string& /*state*/) {}
  /// The run has ended; `p` is the last state (the failing one when it failed).
  virtual void on_finish(const RunResult& /*result*/, const ParticleSet<Dim>& /*p*/) {}
};

/// Runs the simulation from t = 0 to settings.time.end; never throws for a failing simulation: the reason is
/// in the result. `stop` (may be null) is polled every step to end the run early and cleanly, after a
/// checkpoint. Checkpoints go to the observer on the intervals of settings.time. With `resume` (the state of
/// a checkpoint of the same case; `particles` as the case built them), the run goes on from that step and
/// does from there exactly what the run that wrote it did; it throws StateError (before any step) when the
/// state is not one of this case.
template <int Dim>
RunResult run_simulation(const RunSettings<Dim>& settings, ParticleSet<Dim>& particles,
                         RunObserver<Dim>& observer, const std::atomic<bool>* stop = nullptr,
                         const std::string* resume = nullptr);

extern template RunResult run_simulation<2>(const RunSettings<2>&, ParticleSet<2>&, RunObserver<2>&,
                                            const std::atomic<bool>*, const std::string*);
extern template RunResult run_simulation<3>(const RunSettings<3>&, ParticleSet<3>&, RunObserver<3>&,
                                            const std::atomic<bool>*, const std::string*);

}  // namespace mps
