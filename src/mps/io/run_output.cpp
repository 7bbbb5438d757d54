#include "mps/io/run_output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "mps/io/atomic_file.hpp"

namespace mps {

SensorCsv::SensorCsv(const std::filesystem::path& path, const std::vector<std::string>& names) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error("cannot write " + path.string());
  std::string header = "t [s]";
  for (const auto& n : names) header += "," + n;
  std::fprintf(file_, "%s\n", header.c_str());
  flush();
}

SensorCsv::SensorCsv(const std::filesystem::path& path, std::uint64_t keep_bytes) : path_(path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error || size < keep_bytes)
    throw std::runtime_error(fmt::format("{} is {} than at the checkpoint: it was changed since",
                                         path.string(),
                                         error ? "missing, or no longer readable" : "shorter"));
  std::filesystem::resize_file(path, keep_bytes);
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw std::runtime_error("cannot write " + path.string());
  last_flush_ = std::chrono::steady_clock::now();
}

std::uint64_t SensorCsv::flushed_size() {
  flush();
  const long at = std::ftell(file_);
  if (at < 0)
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  return static_cast<std::uint64_t>(at);
}

SensorCsv::~SensorCsv() {
  if (file_ != nullptr) std::fclose(file_);
}

void SensorCsv::append(double t, std::span<const double> values) {
  std::string line = fmt::format("{:.9g}", t);
  for (double v : values) line += std::isfinite(v) ? fmt::format(",{:.9g}", v) : std::string(",nan");
  line += '\n';
  std::fputs(line.c_str(), file_);
  if (std::chrono::steady_clock::now() - last_flush_ > std::chrono::seconds(2)) flush();
}

void SensorCsv::flush() {
  last_flush_ = std::chrono::steady_clock::now();
  if (std::fflush(file_) != 0 || std::ferror(file_))
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
}

namespace {

/// A particle snapshot of a run folder (particles_NNNNNN.vtu).
bool is_snapshot_file(std::string_view name) {
  return name.starts_with("particles_") && name.ends_with(".vtu");
}

const std::vector<std::string>& solver_columns() {
  static const std::vector<std::string> names{"step",       "ppe_iterations",     "ppe_residual",
                                              "unknowns",   "surface_particles",  "list_builds",
                                              "collisions", "gradient_fallbacks", "step_seconds [s]"};
  return names;
}

}  // namespace

template <int Dim>
RunFolderWriter<Dim>::RunFolderWriter(std::filesystem::path folder, bool snapshots,
                                      const std::vector<std::string>& sensor_names,
                                      CheckpointIdentity identity, const OutputMarks* resume)
    : folder_(std::move(folder)),
      snapshots_(snapshots),
      identity_(std::move(identity)),
      sensor_names_(sensor_names),
      resume_(resume),
      pvd_(folder_ / "particles.pvd") {}

template <int Dim>
void RunFolderWriter<Dim>::on_start(Index) {
  if (resume_ == nullptr) {
    csv_.emplace(folder_ / "sensors.csv", sensor_names_);
    solver_.emplace(folder_ / "solver.csv", solver_columns());
    return;
  }
  // a resumed run: the CSV files cut back to where they stood at the checkpoint, and the snapshots written
  // after it (the last state of an interrupted run) removed
  csv_.emplace(folder_ / "sensors.csv", resume_->sensors_bytes);
  solver_.emplace(folder_ / "solver.csv", resume_->solver_bytes);
  std::vector<std::string> kept;
  for (const auto& entry : resume_->snapshots) kept.push_back(entry.second);
  for (const auto& entry : std::filesystem::directory_iterator(folder_)) {
    const std::string name = entry.path().filename().string();
    if (is_snapshot_file(name) && std::find(kept.begin(), kept.end(), name) == kept.end())
      std::filesystem::remove(entry.path());
  }
  if (snapshots_) pvd_.reset(resume_->snapshots);
}

template <int Dim>
void RunFolderWriter<Dim>::on_snapshot(Index number, Real t, const ParticleSet<Dim>& p) {
  if (!snapshots_) return;
  const std::string name = fmt::format("particles_{:06d}.vtu", number);
  write_vtu(folder_ / name, p);
  pvd_.add(t, name);
}

template <int Dim>
void RunFolderWriter<Dim>::on_sample(Real t, std::span<const Real> values) {
  csv_->append(t, values);
}

template <int Dim>
void RunFolderWriter<Dim>::on_step(Index step, Real t, const StepReport& r) {
  const double values[] = {static_cast<double>(step),
                           static_cast<double>(r.solve.iterations),
                           r.solve.relative_residual,
                           static_cast<double>(r.unknowns),
                           static_cast<double>(r.surface_particles),
                           static_cast<double>(r.list_builds),
                           static_cast<double>(r.collisions),
                           static_cast<double>(r.gradient_fallbacks),
                           r.wall_seconds};
  solver_->append(t, values);
}

template <int Dim>
void RunFolderWriter<Dim>::on_checkpoint(Index step, Real t, const std::string& state) {
  Checkpoint c;
  c.identity = identity_;
  c.step = step;
  c.time = t;
  c.outputs.sensors_bytes = csv_->flushed_size();
  c.outputs.solver_bytes = solver_->flushed_size();
  c.outputs.snapshots = pvd_.entries();
  c.state = state;
  write_checkpoint(folder_, c);
}

template <int Dim>
void RunFolderWriter<Dim>::on_finish(const RunResult& result, const ParticleSet<Dim>&) {
  if (csv_) csv_->flush();
  if (solver_) solver_->flush();
  if (result.status == "completed") remove_checkpoints(folder_);
}

namespace {

/// One event of the run checks as a table (an empty table when it did not happen).
toml::table event_table(const ParticleEvent& e, int dimension) {
  if (!e.happened()) return {};
  toml::array position;
  for (int d = 0; d < dimension; ++d) position.push_back(e.position[d]);
  toml::table t{{"step", e.step},
                {"time", e.time},
                {"particle", static_cast<int64_t>(e.particle)},
                {"position", position},
                {"speed", e.speed}};
  if (!e.where.empty()) t.insert("where", e.where);
  return t;
}

toml::table checks_table(const RunChecks& c, int dimension) {
  return toml::table{
      {"speed_bound", c.speed_bound},
      {"max_speed", c.max_speed},
      {"fastest_fluid_particle", event_table(c.fastest, dimension)},
      {"first_over_speed_bound", event_table(c.over_bound, dimension)},
      {"wall_entries", c.wall_entries},
      {"first_wall_entry", event_table(c.first_wall_entry, dimension)},
      {"lost", toml::table{{"through_walls", c.lost_through_walls},
                           {"past_walls", c.lost_past_walls},
                           {"first", event_table(c.first_lost, dimension)}}},
  };
}

}  // namespace

void write_summary(const std::filesystem::path& path, const RunSummary& s) {
  const RunResult& r = s.result;
  const Index particles = s.fluid + s.wall + s.dummy + s.rigid;
  const double particle_steps = static_cast<double>(particles) * std::max<Index>(r.steps, 1);
  toml::table stages;
  for (int k = 0; k < static_cast<int>(Stage::count); ++k)
    stages.insert(std::string(to_string(static_cast<Stage>(k))), r.stages.seconds(static_cast<Stage>(k)));
  toml::array shares;
  for (double share : r.thread_shares) shares.push_back(share);
  toml::table radii;
  for (const auto& radius : s.radii)
    radii.insert(
        radius.name,
        toml::table{{"radius_l0", radius.radius_l0}, {"n0", radius.n0}, {"lambda_l0sq", radius.lambda_l0sq}});
  toml::array bodies;
  for (const auto& b : s.bodies)
    bodies.push_back(toml::table{{"body", b.body},
                                 {"particles", static_cast<int64_t>(b.particles)},
                                 {"area", b.area},
                                 {"mass", b.mass},
                                 {"density", b.density},
                                 {"inertia", b.inertia},
                                 {"centre_of_mass", toml::array{b.centre[0], b.centre[1]}},
                                 {"sinks", b.sinks},
                                 {"archimedes_draft", b.draft}});
  toml::array wave_makers;
  for (const auto& w : s.wave_makers)
    wave_makers.push_back(toml::table{{"wall", w.wall},
                                      {"motion", w.motion},
                                      {"law", w.law},
                                      {"period", w.period},
                                      {"depth", w.depth},
                                      {"hinge_height", w.hinge_height},
                                      {"stroke", w.stroke},
                                      {"angle_amplitude", w.angle_amplitude},
                                      {"kh", w.kh},
                                      {"wavelength", w.wavelength},
                                      {"group_velocity", w.group_velocity},
                                      {"height", w.height},
                                      {"first_move", w.first_move},
                                      {"absorption", w.absorption},
                                      {"absorption_gauge", w.absorption_gauge},
                                      {"absorption_near_field", w.absorption_near_field}});
  toml::array sensors;
  for (const auto& f : s.sensors)
    sensors.push_back(toml::table{{"name", f.name},
                                  {"unit", f.unit},
                                  {"place", f.place},
                                  {"fluid_particles_at_start", static_cast<int64_t>(f.fluid_at_start)},
                                  {"read_nothing", f.read_nothing}});
  toml::table settings;
  try {
    settings = toml::parse(s.resolved_toml);
  } catch (const toml::parse_error&) {
  }
  toml::table doc{
      {"status", r.status},
      {"reason", r.reason},
      {"case", s.case_name},
      {"scheme", s.scheme},
      {"git_commit", s.git_commit},
      {"threads", s.threads},
      {"thread_shares", shares},
      {"thread_governor", toml::table{{"trials", r.thread_trials},
                                      {"switches", r.thread_switches},
                                      {"steps_on_one_thread", r.steps_on_one_thread},
                                      {"chose_one_thread", r.chose_one_thread}}},
      {"particles", toml::table{{"fluid", s.fluid},
                                {"wall", s.wall},
                                {"dummy", s.dummy},
                                {"rigid", s.rigid},
                                {"total", particles}}},
      {"particles_lost", r.particles_lost},
      {"checks", checks_table(r.checks, s.dimension)},
      {"steps", r.steps},
      {"simulated_time", r.end_time},
      {"snapshots", r.snapshots},
      {"checkpoints", r.checkpoints},
      {"resumed_at_step", r.resumed_at},
      {"wall_seconds", r.wall_seconds},
      {"process_seconds", s.process_seconds},
      {"peak_memory_bytes", static_cast<int64_t>(s.peak_memory_bytes)},
      {"peak_memory_bytes_per_particle",
       static_cast<double>(s.peak_memory_bytes) / std::max<Index>(particles, 1)},
      {"seconds_per_step", r.wall_seconds / std::max<Index>(r.steps, 1)},
      {"microseconds_per_particle_step", 1e6 * r.wall_seconds / particle_steps},
      {"time_per_stage", stages},
      {"ppe", toml::table{{"solver", s.solver},
                          {"mean_iterations", r.mean_iterations},
                          {"max_iterations", r.max_iterations},
                          {"max_relative_residual", r.max_relative_residual},
                          {"mean_unknowns", r.mean_unknowns},
                          {"coarse", toml::table{{"solves", r.coarse_solves},
                                                 {"mean_aggregates", r.mean_coarse_aggregates},
                                                 {"factorisations", r.coarse_factorisations},
                                                 {"max_factor_entries", r.max_coarse_factor_entries},
                                                 {"split_solves", r.split_coarse_solves}}}}},
      {"free_surface", toml::table{{"mean_particles", r.mean_surface_particles}}},
      {"gradient_fallbacks",
       toml::table{{"mean", r.mean_gradient_fallbacks}, {"max", r.max_gradient_fallbacks}}},
      {"collisions", static_cast<int64_t>(r.collisions)},
      {"neighbor_list_builds", r.list_builds},
      {"reference_values", radii},
      {"wave_makers", wave_makers},
      {"bodies", bodies},
      {"sensors", sensors},
      {"settings", settings},
  };
  std::ostringstream out;
  out << toml::json_formatter{doc} << "\n";
  write_file_atomically(path, out.str());
}

long long peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return 1024LL * std::atoll(line.c_str() + 6);
  return 0;
}

void lock_run_folder(const std::filesystem::path& folder) {
  // a second flock from this process on another descriptor of the file would be refused as another run's
  static std::vector<std::filesystem::path> held;
  std::error_code ignored;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(folder, ignored);
  if (std::find(held.begin(), held.end(), canonical) != held.end()) return;
  const std::filesystem::path path = folder / ".mps.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(fmt::format("cannot create {}: {}", path.string(), std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    ::close(fd);
    throw std::runtime_error(
        fmt::format("another run (process {}) is writing into this folder; give another --out",
                    n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "?"));
  }
  held.push_back(canonical);
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) < 0) {
    // the lock holds without the process number in it
  }
  // held until the process ends: the kernel releases it then, however the process ends
}

namespace {

/// A file that only a run writes: its presence means the folder holds a run.
bool is_run_file(std::string_view name) {
  return is_snapshot_file(name) || name == "particles.pvd" || name == "sensors.csv" || name == "solver.csv" ||
         name == "summary.json" || name == "case.toml" || is_checkpoint_file(name);
}

}  // namespace

void clear_run_folder(const std::filesystem::path& folder) {
  if (!std::filesystem::exists(folder)) return;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    const bool ours = is_run_file(name) || name == "sensors.png" || name.starts_with("motion_wall");
    if (ours && entry.is_regular_file()) std::filesystem::remove(entry.path());
  }
}

EarlierRun earlier_run_in(const std::filesystem::path& folder) {
  EarlierRun run;
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) return run;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (is_run_file(name)) run.files.push_back(name);
  }
  std::sort(run.files.begin(), run.files.end());
  if (!run.found()) return run;
  std::ifstream in(folder / "summary.json");
  if (in) {
    try {
      const nlohmann::json summary = nlohmann::json::parse(in);
      run.status = summary.value("status", "");
      run.case_name = summary.value("case", "");
      run.reason = summary.value("reason", "");
      run.steps = summary.value("steps", Index{0});
      run.simulated_time = summary.value("simulated_time", 0.0);
    } catch (const std::exception&) {
      // a summary cut short (a full disk): the files alone say that a run was here
    }
  }
  if (std::any_of(run.files.begin(), run.files.end(),
                  [](const std::string& n) { return is_checkpoint_file(n); })) {
    try {
      const FoundCheckpoint newest = read_newest_checkpoint(folder);
      run.resumable = true;
      if (newest.checkpoint.step > run.steps) {
        run.steps = newest.checkpoint.step;
        run.simulated_time = newest.checkpoint.time;
      }
    } catch (const std::exception&) {
      // no whole checkpoint: nothing to resume from
    }
  }
  return run;
}

std::string EarlierRun::describe() const {
  const std::string name = case_name.empty() ? "a run" : case_name;
  const std::string where = fmt::format("t = {:.6g} s (step {})", simulated_time, steps);
  std::string text;
  if (status == "completed")
    text = fmt::format("{}, completed ({:.6g} s, {} steps)", name, simulated_time, steps);
  else if (status == "failed")
    text = fmt::format("{}, failed at {}{}", name, where, reason.empty() ? "" : ": " + reason);
  else if (status == "interrupted")
    text = fmt::format("{}, interrupted at {}", name, where);
  else if (status == "running")
    text = fmt::format("{}, stopped without finishing (killed, or the machine went down) at {}", name, where);
  else
    text = fmt::format("the outputs of a run ({})", fmt::join(files, ", "));
  if (status != "completed") text += resumable ? ", with a checkpoint" : ", without a whole checkpoint";
  return text;
}

template class RunFolderWriter<2>;
template class RunFolderWriter<3>;

}  // namespace mps
