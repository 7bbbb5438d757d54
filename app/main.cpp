/// The mps command line: `run`, `resume`, `check` and `study`. The only place that sees CLI11.
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "mps: Moving Particle Semi-implicit solver for violent free-surface flows (Cheng, Bellezi & Amaro "
      "Jr.)"};
  app.require_subcommand(1);

  std::string case_file, out;
  mps::app::RunOptions options;
  mps::app::StudyOptions study;
  std::string schemes, dts;

  // what every command that runs cases takes: the threads, their split, the output on the terminal
  const auto running_options = [&options](CLI::App* command) {
    command->add_option("--threads", options.threads, "number of threads (default: all cores)")
        ->check(CLI::PositiveNumber);
    command->add_flag(
        "--static-split", options.static_split,
        "give every thread an equal share of each loop (default: shares adapted to the threads' "
        "measured speeds)");
    command->add_flag("--quiet", options.quiet, "print nothing but errors");
  };

  auto* run = app.add_subcommand("run", "Run a case; outputs go to the run folder");
  run->add_option("CASE", case_file, "case file (TOML)")
      ->required();  // a missing file: load_case says so, exit 2
  run->add_option("--out", out, "run folder (default: runs/<case name>)");
  run->add_option("--set", options.sets, "override a case key, e.g. --set time.dt=2e-4 (repeatable)")
      ->allow_extra_args(false);
  running_options(run);
  run->add_option("--checkpoint-every", options.checkpoint_every,
                  "simulated seconds between checkpoints (output.checkpoint_every; there is also one every "
                  "10 minutes of wall time, and one when the run is stopped by Ctrl-C or SIGTERM)")
      ->check(CLI::NonNegativeNumber);

  std::string run_dir;
  auto* resume = app.add_subcommand(
      "resume",
      "Continue a stopped run from its last checkpoint; its outputs go on as if it had never stopped");
  resume->add_option("RUN_DIR", run_dir, "the run folder")->required();
  running_options(resume);

  auto* check = app.add_subcommand(
      "check", "Validate a case; print its particle counts, n0, lambda and time-step figures");
  check->add_option("CASE", case_file, "case file (TOML)")
      ->required();  // a missing file: load_case says so, exit 2
  check->add_option("--set", options.sets, "override a case key (repeatable)")->allow_extra_args(false);

  auto* st =
      app.add_subcommand("study", "Run a case with several schemes and time steps and compare one sensor");
  st->add_option("CASE", case_file, "case file (TOML)")
      ->required();  // a missing file: load_case says so, exit 2
  st->add_option("--schemes", schemes, "comma-separated scheme names, or all (e.g. O-PND,P-PND-DF-HG)")
      ->required();
  st->add_option("--dt", dts, "comma-separated time steps [s] (e.g. 2e-3,2e-4)")->required();
  st->add_option("--sensor", study.sensor, "the sensor to compare (a name from the case)")->required();
  st->add_option("--out", out, "study folder (default: studies/<case name>)");
  st->add_option("--set", options.sets, "override a case key in every run (repeatable)")
      ->allow_extra_args(false);
  st->add_option("--from", study.from,
                 "start of the statistics window [s] (default: end of the settling phase)");
  st->add_option("--window", study.window,
                 "moving-average window of the oscillation index [s] (default 0.2)");
  running_options(st);

  CLI11_PARSE(app, argc, argv);
  auto split = [](const std::string& text) {
    std::vector<std::string> parts;
    std::size_t at = 0;
    while (at <= text.size()) {
      const std::size_t comma = text.find(',', at);
      const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      if (!part.empty()) parts.push_back(part);
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    return parts;
  };
  try {
    if (run->parsed()) return mps::app::run(case_file, out, options);
    if (check->parsed()) return mps::app::check(case_file, options.sets);
    if (resume->parsed()) return mps::app::resume(run_dir, options);
    if (st->parsed()) {
      study.schemes = split(schemes);
      study.dts = split(dts);
      return mps::app::study(case_file, out, options, study);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
