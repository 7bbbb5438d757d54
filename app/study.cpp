/// `mps study`: one case over several schemes and time steps, compared on one sensor.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "mps/core/parallel.hpp"
#include "mps/io/series_file.hpp"
#include "mps/sensors/time_series.hpp"
#include "plots.hpp"
#include "run_support.hpp"

namespace mps::app {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> all_schemes{"O-PND",    "P-PND",       "O-PND-DF",
                                           "P-PND-DF", "O-PND-DF-HG", "P-PND-DF-HG"};

/// Records the samples of one sensor column during a run.
template <int Dim>
class SeriesRecorder : public RunObserver<Dim> {
 public:
  explicit SeriesRecorder(std::size_t column) : column_(column) {}
  void on_sample(Real t, std::span<const Real> values) override {
    t_.push_back(t);
    v_.push_back(values[column_]);
  }
  const std::vector<Real>& t() const { return t_; }
  const std::vector<Real>& v() const { return v_; }

 private:
  std::size_t column_;
  std::vector<Real> t_, v_;
};

/// One combination of the study.
struct Combination {
  std::string scheme, dt, folder_name;
  std::vector<std::string> sets;
};

/// One row of study.csv: its combination and its line.
struct StudyRow {
  std::string scheme, dt, line;
};

/// The columns of study.csv (the last three are the settings the statistics were computed with).
constexpr const char* study_header =
    "scheme,dt,status,mean,max,oscillation_index,samples,ppe_mean_iterations,ppe_max_iterations,"
    "mean_surface_particles,mean_gradient_fallbacks,steps,wall_seconds,sensor,from,window";

/// study.csv for a folder that may hold an earlier study's table: its rows are kept, in their order, where
/// they were computed with the same sensor, from and window and their run folder is still there, the
/// combinations run now replacing theirs in place and the new ones appended; so that schemes run one at a
/// time into one folder make one table. A table of another format is replaced whole.
std::string merged_study_table(const fs::path& folder, const std::string& settings,
                               const std::vector<StudyRow>& rows) {
  const std::size_t columns = io::split_csv_line(study_header).size();
  std::vector<StudyRow> table;
  std::ifstream in(folder / "study.csv");
  std::string line;
  if (in && std::getline(in, line) && line == study_header)
    while (std::getline(in, line)) {
      const auto cells = io::split_csv_line(line);
      if (cells.size() != columns) continue;
      const auto n = cells.size();
      if (fmt::format("{},{},{}", cells[n - 3], cells[n - 2], cells[n - 1]) == settings &&
          fs::exists(folder / (cells[0] + "_dt" + cells[1]) / "summary.json"))
        table.push_back({cells[0], cells[1], line});
    }
  for (const auto& row : rows) {
    auto same = std::find_if(table.begin(), table.end(),
                             [&](const StudyRow& r) { return r.scheme == row.scheme && r.dt == row.dt; });
    if (same != table.end())
      *same = row;
    else
      table.push_back(row);
  }
  std::string csv = std::string(study_header) + "\n";
  for (const auto& r : table) csv += r.line + "\n";
  return csv;
}

}  // namespace

int study(const fs::path& file, const std::string& out, const RunOptions& options,
          const StudyOptions& study) {
  std::vector<std::string> schemes;
  for (const auto& s : study.schemes) {
    if (s == "all")
      schemes.insert(schemes.end(), all_schemes.begin(), all_schemes.end());
    else
      schemes.push_back(s);
  }
  std::vector<InputProblem> problems;
  if (schemes.empty()) problems.push_back({"--schemes", "give at least one scheme (or all)"});
  if (study.dts.empty()) problems.push_back({"--dt", "give at least one time step"});
  for (const auto& dt : study.dts) {
    char* end = nullptr;
    const double v = std::strtod(dt.c_str(), &end);
    if (end == dt.c_str() || *end != '\0' || !(v > 0))
      problems.push_back({"--dt", fmt::format("\"{}\" is not a positive number", dt)});
  }
  if (!(study.window > 0)) problems.push_back({"--window", "must be greater than 0"});
  if (!problems.empty()) return report_input_error(file, InputError(problems));

  // validate every combination before anything runs (and before any folder exists)
  std::vector<Combination> combinations;
  std::string case_name;
  std::size_t column = 0;
  double from = study.from;
  for (const auto& dt : study.dts)
    for (const auto& scheme : schemes) {
      Combination c{scheme, dt, scheme + "_dt" + dt, options.sets};
      c.sets.push_back("pressure.scheme=" + scheme);
      c.sets.push_back("time.dt=" + dt);
      try {
        const AnyCase any = load_case(file, c.sets);
        const bool found = std::visit(
            [&](const auto& loaded) {
              case_name = loaded.name;
              std::size_t k = 0;
              for (; k < loaded.run.sensors.size() && loaded.run.sensors[k].name != study.sensor; ++k) {
              }
              column = k;
              if (study.from < 0) from = loaded.run.settling.duration;
              return k < loaded.run.sensors.size();
            },
            any);
        if (!found) {
          problems.push_back({"--sensor", fmt::format("the case has no sensor named \"{}\"", study.sensor)});
          return report_input_error(file, InputError(problems));
        }
      } catch (const InputError& e) {
        fmt::print(stderr, "with {} and dt = {}:\n", scheme, dt);
        return report_input_error(file, e);
      }
      combinations.push_back(std::move(c));
    }
  if (options.threads > 0) set_thread_count(options.threads);
  adaptive_shares() = !options.static_split;
  const fs::path folder = out.empty() ? fs::path("studies") / case_name : fs::path(out);
  // the combinations' folders that hold runs: refused, all of them, before anything runs or is written
  if (!options.overwrite) {
    std::vector<std::pair<fs::path, EarlierRun>> taken;
    for (const auto& combination : combinations)
      if (EarlierRun earlier = earlier_run_in(folder / combination.folder_name); earlier.found())
        taken.emplace_back(folder / combination.folder_name, std::move(earlier));
    if (!taken.empty()) {
      fmt::print(stderr, "error: {} of the study's {} run folders hold runs already:\n", taken.size(),
                 combinations.size());
      for (const auto& [run_folder, earlier] : taken)
        fmt::print(stderr, "  {}: {}\n", run_folder.string(), earlier.describe());
      fmt::print(stderr,
                 "  nothing was run or written; what to type instead:\n"
                 "    to keep them, study elsewhere:  the same command with --out OTHER_FOLDER\n"
                 "    to run only the others:         the same command without those schemes or time steps "
                 "(study.csv keeps their rows)\n"
                 "    to replace them:                the same command with --overwrite\n");
      return 3;
    }
  }
  fs::create_directories(folder);

  const std::string settings = fmt::format("{},{:g},{:g}", study.sensor, from, study.window);
  std::vector<StudyRow> rows;
  if (!options.quiet)
    fmt::print("study of {} on sensor {}: {} runs; statistics over t >= {:g} s, oscillation window {:g} s\n",
               case_name, study.sensor, combinations.size(), from, study.window);
  int failures = 0;
  for (const auto& combination : combinations) {
    AnyCase any = load_case(file, combination.sets);
    const int status = std::visit(
        [&](auto& c) {
          constexpr int Dim = std::remove_reference_t<decltype(c)>::dimension;
          c.run.adaptive_threads = options.threads <= 0;
          const fs::path run_folder = folder / combination.folder_name;
          try {
            prepare_run_folder(run_folder, c, options.overwrite);
          } catch (const RunFolderTaken& taken) {  // written into since the study started
            return report_taken_folder(taken);
          } catch (const std::exception& e) {
            fmt::print(stderr, "error: cannot prepare the run folder {}: {}\n", run_folder.string(),
                       e.what());
            return 3;
          }
          SeriesRecorder<Dim> series(column);
          // one line per run in the study; the live progress line only on a terminal
          const RunSummary s = execute(c, run_folder, options.quiet || isatty(STDOUT_FILENO) == 0, {&series});
          if (stop_requested) {
            fmt::print(stderr, "study interrupted during {}\n", combination.folder_name);
            return 130;
          }
          const auto stats = signal_statistics(series.t(), series.v(), from, c.run.time.end, study.window);
          const RunResult& r = s.result;
          failures += r.status != "completed";
          rows.push_back({combination.scheme, combination.dt,
                          fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{},{:.4g},{},{:.4g},{:.4g},{},{:.4g},{}",
                                      combination.scheme, combination.dt, r.status, stats.mean, stats.maximum,
                                      stats.oscillation_index, stats.samples, r.mean_iterations,
                                      r.max_iterations, r.mean_surface_particles, r.mean_gradient_fallbacks,
                                      r.steps, r.wall_seconds, settings)});
          if (!options.quiet || r.status != "completed")
            fmt::print(
                "{:<22} {:<10} {:>7} steps {:>8.1f} s   {}: mean {:.6g}  max {:.6g}  oscillation index "
                "{:.4g}  PPE "
                "{:.1f} it{}\n",
                combination.folder_name, r.status, r.steps, r.wall_seconds, study.sensor, stats.mean,
                stats.maximum, stats.oscillation_index, r.mean_iterations,
                r.status == "completed" ? "" : "  (" + r.reason + ")");
          return -1;
        },
        any);
    if (status >= 0) return status;
  }
  const std::string csv = merged_study_table(folder, settings, rows);
  { std::ofstream(folder / "study.csv") << csv; }
  // one plot per time step, drawn by the project's matplotlib script
  if (const std::string why = draw_plots(
          {"study", folder.string(), "--sensor", study.sensor, "--from", fmt::format("{:g}", from)});
      !why.empty())
    fmt::print(stderr, "note: the study's plots were not drawn: {}\n", why);
  if (!options.quiet) fmt::print("study       {}\n", (folder / "study.csv").string());
  return failures == 0 ? 0 : 1;
}

}  // namespace mps::app
