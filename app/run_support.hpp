#pragma once
/// What the run and study commands share: preparing a run folder, running a case into it, printing.
#include <filesystem>
#include <vector>

#include "commands.hpp"
#include "mps/core/error.hpp"
#include "mps/io/case.hpp"
#include "mps/io/checkpoint_file.hpp"
#include "mps/io/run_output.hpp"

namespace mps::app {

/// Prints every problem of an invalid case to stderr; returns the exit status 2.
int report_input_error(const std::filesystem::path& file, const InputError& e);

/// The particle counts, reference values, scheme and time-step figures of a case.
void print_case_facts(const Case& c);

/// Creates (or clears) the run folder and writes case.toml; throws std::runtime_error when it cannot.
void prepare_run_folder(const std::filesystem::path& folder, const Case& c);

/// Runs a loaded case into a prepared folder (snapshots, sensors.csv, solver.csv, summary.json), with
/// progress unless quiet, and with `extra` observers; returns the summary it wrote.
/// With `resume` (a checkpoint of this folder, checked by `resume`), the run goes on from it and appends
/// to the outputs.
RunSummary execute(Case& c, const std::filesystem::path& folder, bool quiet,
                   std::vector<RunObserver<2>*> extra = {}, const Checkpoint* resume = nullptr);

/// The end-of-run report: status, cost, PPE statistics and the split of the time over the stages.
void print_run_report(const RunSummary& s, const std::filesystem::path& folder, bool quiet);

/// Exit status of a finished run: 0 completed, 1 failed, 130 interrupted.
int exit_status(const RunSummary& s);

}  // namespace mps::app
