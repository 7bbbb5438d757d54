#include "mps/time/run_loop.hpp"

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "mps/core/error.hpp"
#include "mps/core/parallel.hpp"
#include "mps/core/state_archive.hpp"
#include "mps/core/thread_governor.hpp"

namespace mps {

namespace {

/// Throws when a particle holds a non-finite position, velocity or pressure.
template <int Dim>
void check_finite(const ParticleSet<Dim>& p) {
  const Index bad = parallel_max<Index>(p.n_active(), Index(-1), [&](Index i) -> Index {
    const bool ok = p.position[i].allFinite() && p.velocity[i].allFinite() && std::isfinite(p.pressure[i]);
    return ok ? Index(-1) : i;
  });
  if (bad < 0) return;
  throw SimulationError(fmt::format(
      "non-finite {} at {} particle {} (velocity {:.3g} m/s, pressure {:.3g} Pa)",
      p.position[bad].allFinite() ? (p.velocity[bad].allFinite() ? "pressure" : "velocity") : "position",
      to_string(p.kind[bad]), p.id[bad], p.velocity[bad].norm(), p.pressure[bad]));
}

/// True when x is outside the domain box.
template <int Dim>
bool outside(const DomainSettings<Dim>& d, const Vec<Dim>& x) {
  return !((x.array() >= d.lower.array()).all() && (x.array() <= d.upper.array()).all());
}

/// What the loop sums and counts from step to step, besides the result (stored as its bytes in checkpoints).
struct LoopTotals {
  Index samples = 0;
  Real last_snapshot = -1;
  Index regular_snapshots = 1;  // those on the output interval (the extra output_times are not counted)
  std::size_t next_extra = 0;   // the next of the extra output times
  Index timed_checkpoints = 1;  // the next multiple of the checkpoint interval
  long long iterations = 0;
  double unknowns = 0, surface = 0, fallbacks = 0, coarse_aggregates = 0;
  bool settled_reported = false;
};

/// The result's counts so far (the checks are the monitor's, the thread shares this session's).
void save_result(StateWriter& w, const RunResult& r) {
  w.section("result");
  w.put(r.steps), w.put(r.end_time), w.put(r.wall_seconds), w.put(r.stages.all_seconds());
  w.put(r.particles), w.put(r.particles_lost), w.put(r.snapshots);
  w.put(r.max_iterations), w.put(r.max_relative_residual);
  w.put(r.coarse_solves), w.put(r.coarse_factorisations), w.put(r.max_coarse_factor_entries);
  w.put(r.split_coarse_solves), w.put(r.list_builds), w.put(r.collisions), w.put(r.max_gradient_fallbacks);
  w.put(r.thread_trials), w.put(r.thread_switches), w.put(r.steps_on_one_thread), w.put(r.chose_one_thread);
}

void load_result(StateReader& rd, RunResult& r) {
  rd.section("result");
  rd.get(r.steps), rd.get(r.end_time), rd.get(r.wall_seconds), rd.get(r.stages.all_seconds());
  rd.get(r.particles), rd.get(r.particles_lost), rd.get(r.snapshots);
  rd.get(r.max_iterations), rd.get(r.max_relative_residual);
  rd.get(r.coarse_solves), rd.get(r.coarse_factorisations), rd.get(r.max_coarse_factor_entries);
  rd.get(r.split_coarse_solves), rd.get(r.list_builds), rd.get(r.collisions),
      rd.get(r.max_gradient_fallbacks);
  rd.get(r.thread_trials), rd.get(r.thread_switches), rd.get(r.steps_on_one_thread),
      rd.get(r.chose_one_thread);
}

}  // namespace

template <int Dim>
RunResult run_simulation(const RunSettings<Dim>& settings, ParticleSet<Dim>& particles,
                         RunObserver<Dim>& observer, const std::atomic<bool>* stop,
                         const std::string* resume) {
  RunResult result;
  result.particles = particles.size();
  // the loops' shares carry over from run to run; what they came to is reported per run (load_balance.hpp)
  balance_report().reset();
  // the thread governor: on a machine already contended the run starts on one thread. Before the first
  // parallel region of the run this thread is the run's only runnable one, so the others' are those of
  // other processes; they contend when they and the run's threads outnumber the cores (two samples 2 ms
  // apart)
  const int threads_at_start = thread_count();
  ThreadGovernor governor(settings.adaptive_threads ? threads_at_start : 1);
  bool contended = false;
  int busy_samples = 0;
  const auto contended_at_start = [&] {
    return runnable_threads() - 1 + threads_at_start > omp_get_num_procs();
  };
  if (governor.max_threads() > 1 && contended_at_start()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (contended_at_start()) {
      governor.start_on_one_thread();
      set_thread_count(1);
      contended = true;
      busy_samples = 2;
    }
  }
  SemiImplicitStep<Dim> step(settings.step, settings.walls, settings.bodies);
  step.initialize(particles);
  RunMonitor<Dim> monitor(settings, particles);

  const Real dt = settings.time.dt;
  const Real l0 = settings.step.spacing;
  const Index total_steps = static_cast<Index>(std::llround(settings.time.end / dt));
  const Index fluid_at_start = particles.count(ParticleKind::fluid);
  const Index lost_allowed =
      static_cast<Index>(std::floor(settings.domain.max_lost_fraction * fluid_at_start));

  std::vector<Real> values(settings.sensors.size());
  LoopTotals totals;
  totals.settled_reported = settings.settling.method == SettlingMethod::none;
  while (totals.next_extra < settings.time.output_times.size() &&
         settings.time.output_times[totals.next_extra] < 0.5 * dt)
    ++totals.next_extra;
  Index s = 0;
  Real t = 0;
  if (resume != nullptr) {  // the state of the checkpoint over the case's start
    StateReader r(*resume);
    r.section("run");
    r.get(s), r.get(totals);
    load_result(r, result);
    particles.load_state(r);
    step.load_state(r, particles);
    monitor.load_state(r);
    if (!r.done()) throw StateError("the checkpoint is damaged or of another version (bytes left over)");
    if (s < 0 || s > total_steps)
      throw StateError(
          fmt::format("the checkpoint is at step {}, beyond the {} steps of the case", s, total_steps));
    t = s * dt;
    result.resumed_at = s;
  }
  const Index first_step = s;
  const double wall_before = result.wall_seconds;  // of the sessions before this one

  auto sample = [&](Real at) {
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k] = measure(settings.sensors[k], particles, l0, at, step.body_states());
    observer.on_sample(at, values);
    ++totals.samples;
  };
  auto snapshot = [&](Real at) {
    observer.on_snapshot(result.snapshots++, at, particles);
    totals.last_snapshot = at;
  };
  // an event at t is due when t has reached the next multiple of the interval (to half a step)
  auto due = [dt](Real at, Real interval, Index done) {
    return interval <= 0 || at >= done * interval - 0.5 * dt;
  };
  const auto wall_start = StageTimer::Clock::now();
  auto last_checkpoint = wall_start;
  Index checkpoint_step = resume != nullptr ? s : -1;  // the step of the last checkpoint written or read
  // the state after step `at` (every sum and count of the loop with it), to the observer
  auto checkpoint = [&](Index at) {
    const auto now = StageTimer::Clock::now();
    result.wall_seconds = wall_before + std::chrono::duration<double>(now - wall_start).count();
    RunResult so_far =
        result;  // with the governor's counts of this session, which the result gets at the end
    so_far.thread_trials += governor.trials();
    so_far.thread_switches += governor.switches();
    so_far.steps_on_one_thread += governor.steps_on_one_thread();
    so_far.chose_one_thread = so_far.chose_one_thread || governor.chose_one_thread();
    StateWriter w;
    w.section("run");
    w.put(at), w.put(totals);
    save_result(w, so_far);
    particles.save_state(w);
    step.save_state(w);
    monitor.save_state(w);
    observer.on_checkpoint(at, at * dt, w.bytes());
    ++result.checkpoints;
    checkpoint_step = at;
    last_checkpoint = StageTimer::Clock::now();
  };
  const Real checkpoint_interval = settings.time.checkpoint_interval;
  const double checkpoint_wall_interval = settings.time.checkpoint_wall_interval;

  try {
    observer.on_start(first_step);
    if (resume == nullptr) {
      snapshot(0);
      sample(0);
    }
    for (s = first_step + 1; s <= total_steps; ++s) {
      if (stop != nullptr && stop->load()) {
        result.status = "interrupted";
        result.reason = fmt::format("interrupted at step {} (t = {:.6g} s)", s - 1, t);
        --s;
        if (checkpoint_step != s) checkpoint(s);
        break;
      }
      const Real t_begin = (s - 1) * dt;
      if (settings.adaptive_threads && governor.threads() != thread_count())
        set_thread_count(governor.threads());
      const auto step_start = StageTimer::Clock::now();
      StepReport report =
          step.advance(particles, settling_forcing(settings.settling, t_begin, dt), result.stages);
      report.wall_seconds = std::chrono::duration<double>(StageTimer::Clock::now() - step_start).count();
      // another process competing for a core: more threads runnable than this step's in two samples in a row
      // (one every 4 steps; a read of /proc/stat costs about 16 us; a single sample may catch a passing one)
      if (s % 4 == 0 && governor.max_threads() > 1) {
        busy_samples = runnable_threads() > thread_count() ? busy_samples + 1 : 0;
        contended = busy_samples >= 2;
      }
      governor.record(report.wall_seconds, contended);
      t = s * dt;
      result.steps = s;
      result.end_time = t;
      auto clock = StageTimer::Clock::now();

      if (!report.solve.converged)
        throw SimulationError(fmt::format(
            "the pressure solve did not converge ({} iterations, relative residual {:.3g} above the "
            "tolerance {:.3g})",
            report.solve.iterations, report.solve.relative_residual, settings.step.solver.tolerance));
      check_finite(particles);
      for (const auto& warning : monitor.after_step(s, t, particles)) observer.on_warning(warning);
      const auto leaving = [&](Index i) {
        return particles.kind[i] == ParticleKind::fluid && outside(settings.domain, particles.position[i]);
      };
      if (monitor.before_loss(s, t, particles, leaving) > 0) {
        const Index left = particles.retire_if(leaving);
        result.particles_lost += left;
        const RunChecks& c = monitor.checks();
        observer.on_event(fmt::format(
            "step {} (t = {:.6g} s): {} particle{} left the domain ({} lost in all: {} through walls, {} "
            "past them)",
            s, t, left, left > 1 ? "s" : "", result.particles_lost, c.lost_through_walls, c.lost_past_walls));
        if (result.particles_lost > lost_allowed)
          throw SimulationError(fmt::format(
              "{} fluid particles left the domain, more than {:.3g}% of the fluid; {}", result.particles_lost,
              100 * settings.domain.max_lost_fraction, monitor.first_loss()));
      }
      if (!totals.settled_reported && t >= settings.settling.duration) {
        observer.on_event(fmt::format("settling finished at t = {:.6g} s", t));
        totals.settled_reported = true;
      }

      observer.on_step(s, t, report);
      totals.iterations += report.solve.iterations;
      result.max_iterations = std::max(result.max_iterations, report.solve.iterations);
      result.max_relative_residual = std::max(result.max_relative_residual, report.solve.relative_residual);
      totals.unknowns += report.unknowns;
      if (report.solve.coarse_aggregates > 0) {
        ++result.coarse_solves;
        totals.coarse_aggregates += report.solve.coarse_aggregates;
        result.coarse_factorisations += report.solve.coarse_factorised;
        result.max_coarse_factor_entries =
            std::max(result.max_coarse_factor_entries, report.solve.coarse_factor_entries);
        result.split_coarse_solves += report.solve.coarse_split;
      }
      totals.surface += report.surface_particles;
      result.list_builds += report.list_builds;
      result.collisions += report.collisions;
      totals.fallbacks += report.gradient_fallbacks;
      result.max_gradient_fallbacks = std::max(result.max_gradient_fallbacks, report.gradient_fallbacks);

      if (due(t, settings.time.sensor_interval, totals.samples)) sample(t);
      // on the output interval, and at each of the extra output times
      const bool regular = settings.time.output_interval > 0 &&
                           due(t, settings.time.output_interval, totals.regular_snapshots);
      bool extra = false;
      for (; totals.next_extra < settings.time.output_times.size() &&
             t >= settings.time.output_times[totals.next_extra] - 0.5 * dt;
           ++totals.next_extra)
        extra = true;
      totals.regular_snapshots += regular;
      if (regular || extra) snapshot(t);
      // a checkpoint on the simulated interval or the wall-clock one (not at the end: the run is complete)
      const bool on_time = checkpoint_interval > 0 && due(t, checkpoint_interval, totals.timed_checkpoints);
      totals.timed_checkpoints += on_time;
      const bool on_wall =
          checkpoint_wall_interval > 0 &&
          std::chrono::duration<double>(StageTimer::Clock::now() - last_checkpoint).count() >=
              checkpoint_wall_interval;
      if ((on_time || on_wall) && s < total_steps) checkpoint(s);
      Progress progress{s,
                        first_step,
                        total_steps,
                        t,
                        settings.time.end,
                        std::chrono::duration<double>(StageTimer::Clock::now() - wall_start).count(),
                        report.solve.iterations,
                        result.particles_lost};
      observer.on_progress(progress);
      result.stages.add(Stage::sensors_output, clock);
    }
    if (s > total_steps) s = total_steps;
  } catch (
      const std::runtime_error& e) {  // a SimulationError, or an output that cannot be written (disk full)
    result.status = "failed";
    result.reason = fmt::format("step {} (t = {:.6g} s): {}", s, s * dt, e.what());
    result.steps = s;
    result.end_time = s * dt;
  }
  result.wall_seconds =
      wall_before + std::chrono::duration<double>(StageTimer::Clock::now() - wall_start).count();
  set_thread_count(threads_at_start);
  result.thread_trials += governor.trials();
  result.thread_switches += governor.switches();
  result.steps_on_one_thread += governor.steps_on_one_thread();
  result.chose_one_thread = result.chose_one_thread || governor.chose_one_thread();
  const Index solved = std::max<Index>(1, result.steps);
  result.mean_iterations = static_cast<double>(totals.iterations) / solved;
  result.mean_unknowns = totals.unknowns / solved;
  result.mean_coarse_aggregates = totals.coarse_aggregates / std::max<Index>(1, result.coarse_solves);
  result.mean_surface_particles = totals.surface / solved;
  result.mean_gradient_fallbacks = totals.fallbacks / solved;
  result.thread_shares = balance_report().mean_shares();
  result.checks = monitor.checks();
  // the last state is always in the snapshots (the failing one too, to see what went wrong)
  const bool last_written =
      result.status == "completed" && std::abs(totals.last_snapshot - result.end_time) < 0.5 * dt;
  try {
    if (!last_written && result.steps > 0) snapshot(result.end_time);
    observer.on_finish(result, particles);
  } catch (
      const std::runtime_error& e) {  // the outputs cannot be completed (disk full): say so, keep the rest
    if (result.status != "failed") {
      result.status = "failed";
      result.reason = fmt::format("at the end of the run: {}", e.what());
    }
  }
  return result;
}

template RunResult run_simulation<2>(const RunSettings<2>&, ParticleSet<2>&, RunObserver<2>&,
                                     const std::atomic<bool>*, const std::string*);
template RunResult run_simulation<3>(const RunSettings<3>&, ParticleSet<3>&, RunObserver<3>&,
                                     const std::atomic<bool>*, const std::string*);

}  // namespace mps
