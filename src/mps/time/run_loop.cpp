#include "mps/time/run_loop.hpp"

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "mps/core/error.hpp"
#include "mps/core/parallel.hpp"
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

}  // namespace

template <int Dim>
RunResult run_simulation(const RunSettings<Dim>& settings, ParticleSet<Dim>& particles,
                         RunObserver<Dim>& observer, const std::atomic<bool>* stop) {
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
  Index samples = 0;
  auto sample = [&](Real t) {
    for (std::size_t k = 0; k < values.size(); ++k)
      values[k] = measure(settings.sensors[k], particles, l0, t, step.body_states());
    observer.on_sample(t, values);
    ++samples;
  };
  Real last_snapshot = -1;
  auto snapshot = [&](Real t) {
    observer.on_snapshot(result.snapshots++, t, particles);
    last_snapshot = t;
  };
  // an event at t is due when t has reached the next multiple of the interval (to half a step)
  auto due = [dt](Real t, Real interval, Index done) {
    return interval <= 0 || t >= done * interval - 0.5 * dt;
  };

  Index regular_snapshots = 1;  // those on the output interval (the extra output_times are not counted)
  std::size_t next_extra = 0;
  while (next_extra < settings.time.output_times.size() && settings.time.output_times[next_extra] < 0.5 * dt)
    ++next_extra;

  long long iterations = 0;
  double unknowns = 0, surface = 0, fallbacks = 0, coarse_aggregates = 0;
  bool settled_reported = settings.settling.method == SettlingMethod::none;
  Index s = 0;
  Real t = 0;
  const auto wall_start = StageTimer::Clock::now();
  try {
    snapshot(0);
    sample(0);
    for (s = 1; s <= total_steps; ++s) {
      if (stop != nullptr && stop->load()) {
        result.status = "interrupted";
        result.reason = fmt::format("interrupted at step {} (t = {:.6g} s)", s - 1, t);
        --s;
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
      if (!settled_reported && t >= settings.settling.duration) {
        observer.on_event(fmt::format("settling finished at t = {:.6g} s", t));
        settled_reported = true;
      }

      observer.on_step(s, t, report);
      iterations += report.solve.iterations;
      result.max_iterations = std::max(result.max_iterations, report.solve.iterations);
      result.max_relative_residual = std::max(result.max_relative_residual, report.solve.relative_residual);
      unknowns += report.unknowns;
      if (report.solve.coarse_aggregates > 0) {
        ++result.coarse_solves;
        coarse_aggregates += report.solve.coarse_aggregates;
        result.coarse_factorisations += report.solve.coarse_factorised;
        result.max_coarse_factor_entries =
            std::max(result.max_coarse_factor_entries, report.solve.coarse_factor_entries);
        result.split_coarse_solves += report.solve.coarse_split;
      }
      surface += report.surface_particles;
      result.list_builds += report.list_builds;
      result.collisions += report.collisions;
      fallbacks += report.gradient_fallbacks;
      result.max_gradient_fallbacks = std::max(result.max_gradient_fallbacks, report.gradient_fallbacks);

      if (due(t, settings.time.sensor_interval, samples)) sample(t);
      // on the output interval, and at each of the extra output times
      const bool regular =
          settings.time.output_interval > 0 && due(t, settings.time.output_interval, regular_snapshots);
      bool extra = false;
      for (; next_extra < settings.time.output_times.size() &&
             t >= settings.time.output_times[next_extra] - 0.5 * dt;
           ++next_extra)
        extra = true;
      regular_snapshots += regular;
      if (regular || extra) snapshot(t);
      Progress progress{s,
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
  result.wall_seconds = std::chrono::duration<double>(StageTimer::Clock::now() - wall_start).count();
  set_thread_count(threads_at_start);
  result.thread_trials = governor.trials();
  result.thread_switches = governor.switches();
  result.steps_on_one_thread = governor.steps_on_one_thread();
  result.chose_one_thread = governor.chose_one_thread();
  const Index solved = std::max<Index>(1, result.steps);
  result.mean_iterations = static_cast<double>(iterations) / solved;
  result.mean_unknowns = unknowns / solved;
  result.mean_coarse_aggregates = coarse_aggregates / std::max<Index>(1, result.coarse_solves);
  result.mean_surface_particles = surface / solved;
  result.mean_gradient_fallbacks = fallbacks / solved;
  result.thread_shares = balance_report().mean_shares();
  result.checks = monitor.checks();
  // the last state is always in the snapshots (the failing one too, to see what went wrong)
  const bool last_written =
      result.status == "completed" && std::abs(last_snapshot - result.end_time) < 0.5 * dt;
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
                                     const std::atomic<bool>*);
template RunResult run_simulation<3>(const RunSettings<3>&, ParticleSet<3>&, RunObserver<3>&,
                                     const std::atomic<bool>*);

}  // namespace mps
