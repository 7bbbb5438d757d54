#pragma once
/// Wall-clock accounting per stage of the time step, so that every microsecond of a step has a name.
#include <array>
#include <chrono>
#include <string_view>

namespace mps {

/// The stages whose cost a run reports (summary.json `time_per_stage`, the split printed at the end of a
/// run).
enum class Stage : int {
  neighbor_search,  ///< cell list, neighbour lists, reordering
  prediction,       ///< viscosity, gravity, predicted positions, collisions
  number_density,   ///< number density (n^t of the divergence-free terms, n*) and free-surface test
  ppe_assembly,     ///< source term and matrix
  ppe_solve,        ///< linear solver
  correction,       ///< pressure gradient, velocity and position update
  bodies,           ///< floating bodies: force, motion, contacts, placement
  sensors_output,   ///< run checks (speed, walls, losses), sensors, snapshots, progress
  count
};

constexpr std::string_view to_string(Stage s) {
  constexpr std::array<std::string_view, static_cast<int>(Stage::count)> names{
      "neighbor_search",         "prediction", "number_density_and_surface", "ppe_assembly", "ppe_solve",
      "gradient_and_correction", "bodies",     "sensors_and_output"};
  return names[static_cast<int>(s)];
}

/// Accumulated seconds per stage.
class StageTimer {
 public:
  using Clock = std::chrono::steady_clock;

  /// Adds the time since `start` to stage `s` and returns the current time (to chain stages).
  Clock::time_point add(Stage s, Clock::time_point start) {
    const auto now = Clock::now();
    seconds_[static_cast<int>(s)] += std::chrono::duration<double>(now - start).count();
    return now;
  }
  double seconds(Stage s) const { return seconds_[static_cast<int>(s)]; }
  double total() const {
    double t = 0;
    for (double s : seconds_) t += s;
    return t;
  }
  /// Every stage's seconds (checkpoints carry them over to the resumed run).
  std::array<double, static_cast<int>(Stage::count)>& all_seconds() { return seconds_; }
  const std::array<double, static_cast<int>(Stage::count)>& all_seconds() const { return seconds_; }

 private:
  std::array<double, static_cast<int>(Stage::count)> seconds_{};
};

/// Times a scope into one stage of a StageTimer.
class ScopedStage {
 public:
  ScopedStage(StageTimer& timer, Stage stage)
      : timer_(timer), stage_(stage), start_(StageTimer::Clock::now()) {}
  ~ScopedStage() { timer_.add(stage_, start_); }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;

 private:
  StageTimer& timer_;
  Stage stage_;
  StageTimer::Clock::time_point start_;
};

}  // namespace mps
