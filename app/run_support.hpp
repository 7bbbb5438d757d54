#pragma once
/// What the run and study commands share: preparing a run folder, running a case into it, printing.
#include <filesystem>
#include <stdexcept>
#include <string>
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
template <int Dim>
void print_case_facts(const Case<Dim>& c);

/// A run folder that holds another run, which the command was not asked to replace.
class RunFolderTaken : public std::runtime_error {
 public:
  RunFolderTaken(std::filesystem::path folder, EarlierRun earlier)
      : std::runtime_error(folder.string() + " holds a run already: " + earlier.describe()),
        folder_(std::move(folder)),
        earlier_(std::move(earlier)) {}
  const std::filesystem::path& folder() const { return folder_; }
  const EarlierRun& earlier() const { return earlier_; }

 private:
  std::filesystem::path folder_;
  EarlierRun earlier_;
};

/// Takes the run folder (created when missing; refused when another process writes into it) and throws
/// RunFolderTaken when it holds a run, unless `overwrite`; nothing in it is changed before that.
void claim_run_folder(const std::filesystem::path& folder, bool overwrite);

/// Claims the run folder, clears an earlier run from it (only with `overwrite`) and writes case.toml and the
/// copies of the series the case reads; throws RunFolderTaken, or std::runtime_error when it cannot.
template <int Dim>
void prepare_run_folder(const std::filesystem::path& folder, const Case<Dim>& c, bool overwrite);

/// Prints why a command does not write into a folder that holds a run, and what to type instead; returns
/// the exit status 3.
int report_taken_folder(const RunFolderTaken& taken);

/// Runs a loaded case into a prepared folder (snapshots, sensors.csv, solver.csv, summary.json), with
/// progress unless quiet, and with `extra` observers; returns the summary it wrote.
/// With `resume` (a checkpoint of this folder, checked by `resume`), the run goes on from it and appends
/// to the outputs.
template <int Dim>
RunSummary execute(Case<Dim>& c, const std::filesystem::path& folder, bool quiet,
                   std::vector<RunObserver<Dim>*> extra = {}, const Checkpoint* resume = nullptr);

/// The end-of-run report: status, cost, PPE statistics and the split of the time over the stages.
void print_run_report(const RunSummary& s, const std::filesystem::path& folder, bool quiet);

/// Exit status of a finished run: 0 completed, 1 failed, 130 interrupted.
int exit_status(const RunSummary& s);

}  // namespace mps::app
