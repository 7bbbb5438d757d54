#include "run_support.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <numbers>

#include <fmt/format.h>

#include "mps/core/parallel.hpp"
#include "mps/io/atomic_file.hpp"
#include "mps/io/build_info.hpp"
#include "mps/operators/reference_values.hpp"
#include "mps/time/run_loop.hpp"
#include "plots.hpp"

namespace mps::app {

std::atomic<bool> stop_requested{false};

namespace {

namespace fs = std::filesystem;

/// The first SIGINT or SIGTERM asks the run to stop after its step (and a checkpoint); a second ends the
/// process at once (only async-signal-safe calls here).
extern "C" void on_signal(int) {
  if (stop_requested.exchange(true)) {
    constexpr char message[] =
        "\nstopped at once (a second signal): the outputs end at the last checkpoint\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(130);
  }
  constexpr char message[] =
      "\nstopping after this step, with a checkpoint (send the signal again to stop at once)\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, message, sizeof message - 1);
}

void catch_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// What a checkpoint of this folder must match to go on: this build, the folder's case.toml and series,
/// the particles the case builds.
template <int Dim>
CheckpointIdentity identity_of(const Case<Dim>& c, const fs::path& folder) {
  static const std::string build = executable_fingerprint();
  std::vector<fs::path> files{folder / "case.toml"};
  for (const auto& input : c.inputs) files.push_back(folder / input.name);
  return {build, std::string(git_commit()), files_fingerprint(files), particles_fingerprint(c.particles)};
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  return s >= 3600 ? fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60)
                   : fmt::format("{:d}:{:02d}", s / 60, s % 60);
}

/// The width of the terminal on stdout in columns (80 when it does not say).
int terminal_columns() {
  winsize size{};
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

/// Live progress: one line rewritten in place on a terminal, plain periodic lines otherwise, nothing when
/// quiet.
template <int Dim>
class ProgressPrinter : public RunObserver<Dim> {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), terminal_(isatty(STDOUT_FILENO) != 0) {}

  void on_progress(const Progress& p) override {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    const double fraction = static_cast<double>(p.step) / std::max<Index>(p.total_steps, 1);
    const bool last_step = p.step == p.total_steps;
    if (terminal_ ? (since < 0.2 && !last_step) : (since < 30 && fraction < next_fraction_ && !last_step))
      return;
    last_ = now;
    while (next_fraction_ <= fraction) next_fraction_ += 0.1;
    const double rate = p.wall_seconds > 0 ? (p.step - p.first_step) / p.wall_seconds : 0;
    const double left = rate > 0 ? (p.total_steps - p.step) / rate : NAN;
    std::string line =
        fmt::format("t = {:.4f} / {:.4f} s  {:3.0f}%  step {}  {:.0f} steps/s  left {}  PPE {} it", p.time,
                    p.end, 100 * fraction, p.step, rate, clock_text(left), p.ppe_iterations);
    if (p.particles_lost > 0) line += fmt::format("  lost {}", p.particles_lost);
    if (terminal_) {
      // one line that fits the terminal (asked every time: it may have been resized), rewritten in place; a
      // line as wide as the terminal would wrap on some terminals, so one column is left free
      const std::size_t width = static_cast<std::size_t>(std::max(20, terminal_columns() - 1));
      if (line.size() > width) line.resize(width);
      fmt::print("\r{:<{}}", line, width);
      if (last_step) fmt::print("\n");
      open_line_ = !last_step;
    } else {
      fmt::print("{}\n", line);
    }
    std::fflush(stdout);
  }

  void on_event(std::string_view message) override {
    if (quiet_) return;
    if (open_line_) fmt::print("\n"), open_line_ = false;
    fmt::print("{}\n", message);
    std::fflush(stdout);
  }

  void on_warning(std::string_view message) override {
    if (quiet_) return;
    if (open_line_) fmt::print("\n"), open_line_ = false;
    std::fflush(stdout);
    fmt::print(stderr, "warning: {}\n", message);
    std::fflush(stderr);
  }

  void on_finish(const RunResult&, const ParticleSet<Dim>&) override {
    if (open_line_) fmt::print("\n"), open_line_ = false;
  }

 private:
  bool quiet_, terminal_;
  bool open_line_ = false;
  double next_fraction_ = 0.1;
  std::chrono::steady_clock::time_point last_{};
};

/// Forwards every call to several observers.
template <int Dim>
class Observers : public RunObserver<Dim> {
 public:
  explicit Observers(std::vector<RunObserver<Dim>*> all) : all_(std::move(all)) {}
  void on_start(Index first_step) override {
    for (auto* o : all_) o->on_start(first_step);
  }
  void on_snapshot(Index n, Real t, const ParticleSet<Dim>& p) override {
    for (auto* o : all_) o->on_snapshot(n, t, p);
  }
  void on_checkpoint(Index s, Real t, const std::string& state) override {
    for (auto* o : all_) o->on_checkpoint(s, t, state);
  }
  void on_sample(Real t, std::span<const Real> v) override {
    for (auto* o : all_) o->on_sample(t, v);
  }
  void on_progress(const Progress& p) override {
    for (auto* o : all_) o->on_progress(p);
  }
  void on_step(Index s, Real t, const StepReport& r) override {
    for (auto* o : all_) o->on_step(s, t, r);
  }
  void on_event(std::string_view m) override {
    for (auto* o : all_) o->on_event(m);
  }
  void on_warning(std::string_view m) override {
    for (auto* o : all_) o->on_warning(m);
  }
  void on_finish(const RunResult& r, const ParticleSet<Dim>& p) override {
    for (auto* o : all_) o->on_finish(r, p);
  }

 private:
  std::vector<RunObserver<Dim>*> all_;
};

const auto program_start = std::chrono::steady_clock::now();

/// Marks summary.json as running once the run has started (a resume refused before its first step leaves
/// the summary of the run it would have continued), and brings it up to date at every checkpoint, once the
/// checkpoint is on disk: a run killed outright (SIGKILL, a reboot) leaves a summary that says how far it
/// got and from where it resumes.
template <int Dim>
class RunningMark : public RunObserver<Dim> {
 public:
  RunningMark(const fs::path& file, RunSummary& summary) : file_(file), summary_(summary) {}
  void on_start(Index) override {
    started_ = std::chrono::steady_clock::now();
    write_summary(file_, summary_);
  }
  void on_checkpoint(Index step, Real t, const std::string&) override {
    RunResult& r = summary_.result;
    r.steps = step;
    r.end_time = t;
    ++r.checkpoints;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    r.reason = fmt::format(
        "running: its last checkpoint is at step {} (t = {:.6g} s); if the process is gone, "
        "mps resume goes on from there",
        step, t);
    write_summary(file_, summary_);
  }

 private:
  fs::path file_;
  RunSummary& summary_;
  std::chrono::steady_clock::time_point started_{};
};

/// Watches every sensor's samples: one that reads 0 or nan at every sample of the run read nothing (a dry
/// probe, a face that stays dry, a gauge the water never reaches), which the summary records and the end
/// of the run says.
template <int Dim>
class SensorWatch : public RunObserver<Dim> {
 public:
  explicit SensorWatch(std::size_t sensors) : read_something_(sensors, false) {}
  void on_sample(Real, std::span<const Real> values) override {
    ++samples_;
    for (std::size_t k = 0; k < values.size() && k < read_something_.size(); ++k)
      if (std::isfinite(values[k]) && values[k] != 0) read_something_[k] = true;
  }
  /// Marks the sensors that read nothing over this session of the run (a resumed run: since it resumed).
  void record(std::vector<SensorFacts>& sensors) const {
    for (std::size_t k = 0; k < sensors.size() && k < read_something_.size(); ++k)
      sensors[k].read_nothing = samples_ > 0 && !read_something_[k];
  }

 private:
  std::vector<bool> read_something_;
  Index samples_ = 0;
};

}  // namespace

int report_input_error(const fs::path& file, const InputError& e) {
  fmt::print(stderr, "error: {} cannot run:\n", file.string());
  for (const auto& p : e.problems()) fmt::print(stderr, "  {}: {}\n", p.key, p.reason);
  return 2;
}

namespace {

/// The four kernel radii of a step with their lattice reference values (names as in summary.json).
template <int Dim>
std::vector<RunSummary::Radius> radius_facts(const StepSettings<Dim>& s) {
  const std::pair<const char*, Real> radii[] = {{"number_density", s.radii.number_density},
                                                {"gradient", s.radii.gradient},
                                                {"divergence", s.radii.divergence},
                                                {"laplacian", s.radii.laplacian}};
  std::vector<RunSummary::Radius> facts;
  for (const auto& [name, r] : radii) {
    const auto ref = lattice_reference<Dim>(r * s.spacing, s.spacing);
    facts.push_back({name, r, ref.n0, ref.lambda / (s.spacing * s.spacing)});
  }
  return facts;
}

/// "(x, y)" or "(x, y, z)" with 4 significant digits.
template <int Dim>
std::string point_text(const Vec<Dim>& x) {
  std::string text = "(";
  for (int d = 0; d < Dim; ++d) text += fmt::format("{}{:.4g}", d ? ", " : "", x[d]);
  return text + ")";
}

}  // namespace

template <int Dim>
void print_case_facts(const Case<Dim>& c) {
  const auto& s = c.run.step;
  const auto& p = c.particles;
  fmt::print("case        {}{}\n", c.name, c.description.empty() ? "" : "  (" + c.description + ")");
  if constexpr (Dim == 3)
    fmt::print("dimension   3 (z vertical), gravity ({:g}, {:g}, {:g}) m/s^2\n", s.gravity[0], s.gravity[1],
               s.gravity[2]);
  fmt::print("particles   {} fluid, {} wall, {} dummy, {} rigid ({} in all), l0 = {:g} m\n",
             p.count(ParticleKind::fluid), p.count(ParticleKind::wall), p.count(ParticleKind::dummy),
             p.count(ParticleKind::rigid), p.size(), s.spacing);
  fmt::print(
      "memory      about {:.0f} MB at its peak (estimated from measured {}D runs: docs/performance.md)\n",
      estimated_memory_bytes(Dim, static_cast<double>(p.size())) / 1e6, Dim);
  for (auto radius : radius_facts(s)) {
    std::replace(radius.name.begin(), radius.name.end(), '_', ' ');
    fmt::print("radius      {:<15} r_e = {:.3g} l0   n0 = {:.6g}   lambda = {:.6g} l0^2\n", radius.name,
               radius.radius_l0, radius.n0, radius.lambda_l0sq);
  }
  const Real dt = c.run.time.dt;
  const Real courant = s.source.c_s * dt / s.spacing;
  const Real delta_t = s.spacing / s.source.c_s;
  if (s.source.density_term == DensityTerm::original)
    fmt::print(
        "scheme      {}: gamma = {:g} (the same as the proposed term with c_s = {:.3g} m/s), alpha = {:g}\n",
        c.scheme, s.source.gamma, std::sqrt(s.source.gamma) * s.spacing / dt, s.alpha);
  else
    fmt::print(
        "scheme      {}: c_s = {:g} m/s, delta_t = l0 / c_s = {:.4g} s, C_r = c_s dt / l0 = {:.3g} "
        "(gamma = C_r^2 = {:.3g}), alpha = {:g}\n",
        c.scheme, s.source.c_s, delta_t, courant, courant * courant, s.alpha);
  fmt::print("            free surface: {}, P = 0 {}, gradient: {}, its reference {}\n",
             s.free_surface.method == FreeSurfaceMethod::npcd ? "NPCD" : "number density",
             s.free_surface.pressure == SurfacePressure::zero ? "at the surface particles"
             : s.free_surface.pressure == SurfacePressure::extrapolated
                 ? "l0 / 2 beyond the surface particles (extrapolated)"
                 : "l0 / 2 beyond the surface particles (hydrostatic)",
             s.gradient.method == GradientMethod::corrected ? "corrected (Wang et al. 2017)" : "zeroth order",
             s.gradient.reference == GradientReference::own ? "the particle's own pressure"
                                                            : "the neighbours' minimum");
  fmt::print("time        dt = {:g} s, end = {:g} s, {} steps, snapshots every {:g} s\n", dt, c.run.time.end,
             std::llround(c.run.time.end / dt), c.run.time.output_interval);
  Real low = INFINITY, high = -INFINITY;
  for (Index i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid)
      low = std::min(low, p.position[i][Dim - 1]), high = std::max(high, p.position[i][Dim - 1]);
  const Real height = high - low + s.spacing;
  const Real speed = std::sqrt(2 * s.gravity.norm() * height);
  fmt::print(
      "courant     flow: sqrt(2 g H) dt / l0 = {:.3g} (H = {:.4g} m, sqrt(2 g H) = {:.3g} m/s); "
      "propagation: c_s dt / l0 = {:.3g}, delta_t = {:.4g} s\n",
      speed * dt / s.spacing, height, speed, courant, delta_t);
  // a particle at the free-fall speed of the water's height crossing a particle spacing in one step: every
  // scheme lost its column within 12 to 80 steps on the dam break at 1.3 (docs/validation.md)
  if (speed * dt > s.spacing)
    fmt::print(
        "warning     the flow Courant number is above 1: the fastest particles would cross more than l0 in "
        "one step, and such runs fail; dt <= {:.2g} s keeps it at 0.5\n",
        0.5 * s.spacing / speed);
  const auto& d = c.run.domain;
  fmt::print(
      "checks      speed bound {:.3g} m/s (3 sqrt(2 g H) unless set: warns once), fails above {:.3g} m/s or "
      "beyond {:.3g}% of the fluid lost\n",
      d.speed_bound, d.max_speed, 100 * d.max_lost_fraction);
  if (s.shifting.coefficient > 0)
    fmt::print("shifting    A = {:g} (dr = -A l0^2 grad C), at most {:g} l0 a step\n", s.shifting.coefficient,
               s.shifting.limit);
  if (s.collision.enabled)
    fmt::print("collisions  below {:g} l0, restitution {:g}\n", s.collision.distance,
               s.collision.restitution);
  else
    fmt::print(
        "warning     collisions are off: splash particles then close in and are thrown apart at many times "
        "their "
        "speed (every scheme failed the dam break without them, docs/validation.md); collision.enabled = "
        "true "
        "is the default\n");
  for (const auto& w : c.wave_makers) {
    const std::string first =
        w.first_move.empty() ? std::string() : fmt::format("; it first moves {}", w.first_move);
    if (w.law == "series") {
      fmt::print("wave maker  {} ({}) moves by a time series{}\n", w.wall, w.motion, first);
      continue;
    }
    fmt::print(
        "wave maker  {} ({}, {}): T = {:g} s, depth {:g} m{}: stroke S = {:.4g} m{}; kh = {:.3g}, L = {:.4g} "
        "m, "
        "c_g = {:.3g} m/s; linear theory H = {:.4g} m (H/L = {:.3g}, H/h = {:.3g}){}\n",
        w.wall, w.motion, w.law, w.period, w.depth,
        w.motion == "flap" ? fmt::format(", hinge {:g} m above the floor", w.hinge_height) : "", w.stroke,
        w.motion == "flap"
            ? fmt::format(" (angle amplitude {:.3g} deg)", w.angle_amplitude * 180 / std::numbers::pi)
            : fmt::format(" (amplitude {:.4g} m)", w.stroke / 2),
        w.kh, w.wavelength, w.group_velocity, w.height, w.height / w.wavelength, w.height / w.depth,
        (first.empty()
             ? first
             : first + " (motion.start = \"forward\" or \"backward\" turns it; docs/case-format.md)") +
            (w.absorption ? fmt::format("; it absorbs the waves that come back to it (active absorption: "
                                        "the elevation read {:.3g} m in front of it, where its near field is "
                                        "{:.2g} of its wave's amplitude)",
                                        w.absorption_gauge, w.absorption_near_field)
                          : std::string()));
  }
  for (const auto& b : c.bodies) {
    fmt::print(
        "body        {}: {} particles, area {:.4g} m^2, mass {:.4g} kg/m (density {:.4g} kg/m^3), centre of "
        "mass "
        "({:.4g}, {:.4g}) m, inertia {:.4g} kg m^2/m\n",
        b.body, b.particles, b.area, b.mass, b.density, b.centre[0], b.centre[1], b.inertia);
    if (b.sinks)
      fmt::print("            denser than the fluid ({:g} kg/m^3): it sinks\n", c.run.step.density);
    else if (std::isfinite(b.water_level))
      fmt::print(
          "            floats at an Archimedes draft of {:.4g} m in still water (level {:g} m); it starts "
          "{}\n",
          b.draft, b.water_level,
          std::abs(b.start_offset) < 1e-9 ? std::string("there")
                                          : fmt::format("{:.3g} m {} that", std::abs(b.start_offset),
                                                        b.start_offset > 0 ? "above" : "below"));
  }
  for (const auto& z : c.run.step.damping_zones)
    fmt::print(
        "damping     {}from {} to {} m: fluid velocities times exp(-{:g} dt s^2) "
        "a step, s "
        "from 0 to 1 across the zone ({:.3g} per step at its end)\n",
        z.name.empty() ? "" : "'" + z.name + "' ", point_text<Dim>(z.start), point_text<Dim>(z.end), z.rate,
        std::exp(-z.rate * c.run.time.dt));
  fmt::print("sensors     {}{}\n", c.sensors.size(),
             c.sensors.empty() ? "" : ", each with what and where it reads:");
  for (const auto& f : c.sensors)
    fmt::print("  {:<16} {}{}\n", fmt::format("{} [{}]", f.name, f.unit), f.place,
               f.fluid_at_start < 0 ? std::string()
                                    : fmt::format("; {} fluid particles there at t = 0", f.fluid_at_start));
  for (const auto& n : c.notes) fmt::print("note        {}: {}\n", n.key, n.reason);
  for (const auto& w : c.warnings) fmt::print("warning     {}: {}\n", w.key, w.reason);
}

void claim_run_folder(const fs::path& folder, bool overwrite) {
  fs::create_directories(folder);
  lock_run_folder(folder);  // before anything in it changes: two runs into one folder would mix their outputs
  if (const EarlierRun earlier = earlier_run_in(folder); earlier.found() && !overwrite)
    throw RunFolderTaken(folder, earlier);
}

template <int Dim>
void prepare_run_folder(const fs::path& folder, const Case<Dim>& c, bool overwrite) {
  claim_run_folder(folder, overwrite);
  clear_run_folder(folder);
  // the files the case reads (motion series), under the names its resolved case.toml gives them
  for (const auto& input : c.inputs)
    fs::copy_file(input.source, folder / input.name, fs::copy_options::overwrite_existing);
  write_file_atomically(folder / "case.toml", c.resolved_toml);
}

template <int Dim>
RunSummary execute(Case<Dim>& c, const fs::path& folder, bool quiet, std::vector<RunObserver<Dim>*> extra,
                   const Checkpoint* resume) {
  std::vector<std::string> names;
  for (const auto& s : c.run.sensors) names.push_back(fmt::format("{} [{}]", s.name, unit_of(s)));
  RunSummary summary;
  summary.case_name = c.name;
  summary.dimension = Dim;
  summary.scheme = c.scheme;
  summary.solver = std::string(to_string(c.run.step.solver.method));
  summary.git_commit = std::string(git_commit());
  summary.resolved_toml = c.resolved_toml;
  summary.threads = thread_count();
  summary.fluid = c.particles.count(ParticleKind::fluid);
  summary.wall = c.particles.count(ParticleKind::wall);
  summary.dummy = c.particles.count(ParticleKind::dummy);
  summary.rigid = c.particles.count(ParticleKind::rigid);
  summary.radii = radius_facts(c.run.step);
  summary.wave_makers = c.wave_makers;
  summary.bodies = c.bodies;
  summary.sensors = c.sensors;
  summary.result.status = "running";
  if (resume != nullptr) summary.result.steps = resume->step, summary.result.end_time = resume->time;
  RunningMark<Dim> running(folder / "summary.json", summary);

  catch_stop_signals();
  RunFolderWriter<Dim> writer(folder, c.output.snapshots, names, identity_of(c, folder),
                              resume != nullptr ? &resume->outputs : nullptr);
  ProgressPrinter<Dim> progress(quiet);
  SensorWatch<Dim> watch(c.run.sensors.size());
  // the writer before the mark: the summary names a checkpoint only once it is on disk
  std::vector<RunObserver<Dim>*> all{&writer, &running, &progress, &watch};
  all.insert(all.end(), extra.begin(), extra.end());
  Observers<Dim> observers(all);
  summary.result = run_simulation<Dim>(c.run, c.particles, observers, &stop_requested,
                                       resume != nullptr ? &resume->state : nullptr);
  watch.record(summary.sensors);
  summary.process_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - program_start).count();
  summary.peak_memory_bytes = peak_resident_bytes();
  try {
    write_summary(folder / "summary.json", summary);
  } catch (const std::exception& e) {  // a full disk: the run's status is still printed, and its exit code
    fmt::print(stderr, "error: {}\n", e.what());
    if (summary.result.status == "completed") {
      summary.result.status = "failed";
      summary.result.reason = e.what();
    }
  }
  // the quick look of the sensors (whatever the status: a failed run's samples are worth a look), by the
  // plotting path mps study uses; a plot that cannot be drawn costs the run nothing
  if (c.output.plot && !c.run.sensors.empty())
    if (const std::string why = draw_plots({"run", folder.string()}); !why.empty() && !quiet)
      fmt::print(stderr, "note: {} was not drawn: {}\n", (folder / "sensors.png").string(), why);
  return summary;
}

void print_run_report(const RunSummary& s, const fs::path& folder, bool quiet) {
  const RunResult& r = s.result;
  const Index particles = s.fluid + s.wall + s.dummy + s.rigid;
  const double particle_steps = static_cast<double>(particles) * std::max<Index>(r.steps, 1);
  if (r.status == "completed") {
    if (!quiet)
      fmt::print("completed   {} steps in {:.2f} s: {:.3g} s per step, {:.3g} us per particle-step\n",
                 r.steps, r.wall_seconds, r.wall_seconds / std::max<Index>(r.steps, 1),
                 1e6 * r.wall_seconds / particle_steps);
  } else {
    fmt::print(stderr, "{}: {}\n", r.status == "failed" ? "error: the run failed at" : "stopped", r.reason);
    if (r.status == "interrupted")
      fmt::print(stderr, "            to go on from there: mps resume {}\n", folder.string());
    else if (r.reason.find("cannot write") != std::string::npos && fs::exists(folder / "checkpoint.mps"))
      fmt::print(stderr,
                 "            its last checkpoint is whole: once there is room (or the folder is moved), mps "
                 "resume {}\n",
                 folder.string());
  }
  if (quiet) return;
  for (const auto& f : s.sensors)
    if (f.read_nothing)
      fmt::print(stderr,
                 "warning: sensor '{}' read 0 (or nan) at every sample{}: {}; check its place (mps check "
                 "prints it)\n",
                 f.name, r.resumed_at >= 0 ? " since the run resumed" : " of the run", f.place);
  fmt::print(
      "PPE         {:.1f} iterations per solve on average, {} at most; largest final residual {:.2g}\n",
      r.mean_iterations, r.max_iterations, r.max_relative_residual);
  if (r.coarse_solves > 0)
    fmt::print(
        "coarse      {:.0f} aggregates on average, factorised for {} of {} solves (largest factor {} "
        "entries), {} solved as two halves\n",
        r.mean_coarse_aggregates, r.coarse_factorisations, r.coarse_solves, r.max_coarse_factor_entries,
        r.split_coarse_solves);
  std::string split;
  for (int k = 0; k < static_cast<int>(Stage::count); ++k) {
    const double sec = r.stages.seconds(static_cast<Stage>(k));
    split += fmt::format("{}{} {:.1f}%", split.empty() ? "" : ", ", to_string(static_cast<Stage>(k)),
                         100 * sec / std::max(r.stages.total(), 1e-300));
  }
  fmt::print("time split  {}\n", split);
  if (!r.thread_shares.empty()) {
    std::string shares;
    for (double share : r.thread_shares)
      shares += fmt::format("{}{:.3f}", shares.empty() ? "" : " / ", share);
    fmt::print("threads     {}, their shares of the particle loops (measured speeds): {}\n", s.threads,
               shares);
  }
  if (r.chose_one_thread)
    fmt::print(
        "threads     {} of {} steps ran on one thread: another process kept a core busy, and one thread was "
        "faster "
        "than {} ({} trials)\n",
        r.steps_on_one_thread, r.steps, s.threads, r.thread_trials);
  if (s.peak_memory_bytes > 0)
    fmt::print("memory      {:.1f} MB peak, {:.0f} B per particle\n", 1e-6 * s.peak_memory_bytes,
               static_cast<double>(s.peak_memory_bytes) / std::max<Index>(particles, 1));
  if (r.particles_lost > 0) fmt::print("lost        {} particles left the domain\n", r.particles_lost);
  fmt::print("output      {}\n", folder.string());
}

int report_taken_folder(const RunFolderTaken& taken) {
  const std::string folder = taken.folder().string();
  fmt::print(stderr, "error: {} holds a run already: {}\n", folder, taken.earlier().describe());
  fmt::print(stderr, "  nothing was written; what to type instead:\n");
  if (taken.earlier().resumable && taken.earlier().status != "completed")
    fmt::print(stderr, "    to go on from its checkpoint:   mps resume {}\n", folder);
  fmt::print(stderr, "    to keep it, write elsewhere:    the same command with --out OTHER_FOLDER\n");
  fmt::print(stderr, "    to replace it:                  the same command with --overwrite\n");
  return 3;
}

int exit_status(const RunSummary& s) {
  if (s.result.status == "completed") return 0;
  return s.result.status == "interrupted" ? 130 : 1;
}

int check(const fs::path& file, const std::vector<std::string>& sets) {
  try {
    const AnyCase c = load_case(file, sets);
    std::visit([](const auto& loaded) { print_case_facts(loaded); }, c);
    fmt::print("ok\n");
    return 0;
  } catch (const InputError& e) {
    return report_input_error(file, e);
  }
}

namespace {

/// The overrides of the options: --set, and --checkpoint-every as the key it sets.
std::vector<std::string> overrides(const RunOptions& options) {
  std::vector<std::string> sets = options.sets;
  if (options.checkpoint_every >= 0)
    sets.push_back(fmt::format("output.checkpoint_every={}", options.checkpoint_every));
  return sets;
}

/// The thread count: the user's when given, else the governor's (all cores, or one on a busy machine).
template <int Dim>
void choose_threads(Case<Dim>& c, const RunOptions& options) {
  if (options.threads > 0) set_thread_count(options.threads);
  c.run.adaptive_threads = options.threads <= 0;
  adaptive_shares() = !options.static_split;
}

/// `mps run` of a loaded case of dimension Dim.
template <int Dim>
int run_case(Case<Dim>& c, const std::string& out, const RunOptions& options) {
  choose_threads(c, options);
  const fs::path folder = out.empty() ? fs::path("runs") / c.name : fs::path(out);
  try {
    prepare_run_folder(folder, c, options.overwrite);
  } catch (const RunFolderTaken& taken) {
    return report_taken_folder(taken);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: cannot prepare the run folder {}: {}\n", folder.string(), e.what());
    return 3;
  }
  if (!options.quiet) {
    print_case_facts(c);
    fmt::print("threads     {}\noutput      {}\n", thread_count(), folder.string());
  }
  const RunSummary summary = execute(c, folder, options.quiet);
  print_run_report(summary, folder, options.quiet);
  return exit_status(summary);
}

/// `mps resume` of the loaded case of a locked run folder.
template <int Dim>
int resume_case(Case<Dim>& c, const fs::path& folder, const RunOptions& options);

}  // namespace

int run(const fs::path& file, const std::string& out, const RunOptions& options) {
  std::optional<AnyCase> c;
  try {
    c = load_case(file, overrides(options));
  } catch (const InputError& e) {
    return report_input_error(file, e);
  }
  return std::visit([&](auto& loaded) { return run_case(loaded, out, options); }, *c);
}

int resume(const fs::path& folder, const RunOptions& options) {
  const fs::path file = folder / "case.toml";
  if (!fs::is_directory(folder)) {
    fmt::print(stderr, "error: cannot resume {}: no such run folder\n", folder.string());
    return 2;
  }
  // what is there, before the folder is touched (taking it writes its lock file)
  if (const EarlierRun earlier = earlier_run_in(folder); !earlier.found()) {
    fmt::print(stderr,
               "error: cannot resume {}: it is not a run folder: no checkpoint.mps (nor any other file of a "
               "run); give the folder that `mps run` wrote into (default runs/<case name>)\n",
               folder.string());
    return 2;
  } else if (earlier.status == "completed") {
    fmt::print(stderr,
               "error: cannot resume {}: its run completed ({:.6g} s, {} steps): there is nothing to go on "
               "with. To run it longer, run the case again with a later time.end\n",
               folder.string(), earlier.simulated_time, earlier.steps);
    return 2;
  } else if (std::none_of(earlier.files.begin(), earlier.files.end(),
                          [](const std::string& n) { return is_checkpoint_file(n); })) {
    fmt::print(
        stderr,
        "error: cannot resume {}: it holds {}; a run stopped before its first checkpoint cannot go on: "
        "run the case again (mps run {} --out {} --overwrite)\n",
        folder.string(), earlier.describe(), (folder / "case.toml").string(), folder.string());
    return 2;
  }
  try {
    lock_run_folder(folder);  // a run still writing into it is not resumed under its feet
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: cannot resume {}: {}\n", folder.string(), e.what());
    return 3;
  }
  std::optional<AnyCase> c;
  try {
    c = load_case(file, {});
  } catch (const InputError& e) {
    return report_input_error(file, e);
  }
  return std::visit([&](auto& loaded) { return resume_case(loaded, folder, options); }, *c);
}

namespace {

template <int Dim>
int resume_case(Case<Dim>& c, const fs::path& folder, const RunOptions& options) {
  const auto refuse = [&](const std::string& why) {
    fmt::print(stderr, "error: cannot resume {}: {}\n", folder.string(), why);
    return 2;
  };
  FoundCheckpoint found;
  try {
    found = read_newest_checkpoint(folder);
  } catch (const StateError& e) {
    return refuse(e.what());
  }
  const CheckpointIdentity& was = found.checkpoint.identity;
  const CheckpointIdentity now = identity_of(c, folder);
  if (was.build != now.build)
    return refuse(fmt::format(
        "its checkpoint was written by another build of mps (commit {}, executable {}; this one is commit "
        "{}, "
        "executable {}): only the same build continues a run to the same bits. Resume it with that build, "
        "or run the case again",
        was.commit, was.build, now.commit, now.build));
  if (was.case_fingerprint != now.case_fingerprint)
    return refuse(
        "its case.toml (or a series file it reads) is not the one the checkpoint was written for: it was "
        "changed since. Put it back, or run the case again");
  if (was.particles_fingerprint != now.particles_fingerprint)
    return refuse("its case.toml does not build the particles the checkpointed run started from");
  choose_threads(c, options);
  if (!options.quiet) {
    for (const auto& p : found.passed_over) fmt::print("passed over {}\n", p);
    fmt::print("resuming    {} from step {} (t = {:.6g} s of {:g} s), {}\nthreads     {}\n", c.name,
               found.checkpoint.step, found.checkpoint.time, c.run.time.end, found.file.filename().string(),
               thread_count());
  }
  RunSummary summary;
  try {
    summary = execute(c, folder, options.quiet, {}, &found.checkpoint);
  } catch (const StateError& e) {
    return refuse(e.what());
  }
  print_run_report(summary, folder, options.quiet);
  return exit_status(summary);
}

}  // namespace

template void print_case_facts<2>(const Case<2>&);
template void print_case_facts<3>(const Case<3>&);
template void prepare_run_folder<2>(const fs::path&, const Case<2>&, bool);
template void prepare_run_folder<3>(const fs::path&, const Case<3>&, bool);
template RunSummary execute<2>(Case<2>&, const fs::path&, bool, std::vector<RunObserver<2>*>,
                               const Checkpoint*);
template RunSummary execute<3>(Case<3>&, const fs::path&, bool, std::vector<RunObserver<3>*>,
                               const Checkpoint*);

}  // namespace mps::app
