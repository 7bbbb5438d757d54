#pragma once
/// Chooses, while a run goes, between all its threads and one. On a quiet machine all threads are faster; on
/// one where another process keeps a core busy, the threads of a step meet at barriers hundreds of times a
/// step (the CG's passes, every parallel loop) and each meeting waits for the thread the scheduler has just
/// descheduled, so that two threads took 2.4 to 3 times as long as one (docs/performance.md). The governor
/// times the steps: it runs a few steps at the other thread count and keeps whichever is faster by their
/// median step time; it tries soon when the machine has more runnable threads than the run (another process
/// competes), and otherwise rarely. Results do not depend on the thread count, so switching changes no bit.
#include <algorithm>
#include <cstdio>
#include <vector>

namespace mps {

struct ThreadGovernorSettings {
  int sample_steps = 12;    ///< steps timed at each count before they are compared
  int contended_gap = 12;   ///< steps on all threads between trials of one while the machine is contended
  int quiet_gap = 2048;     ///< steps on all threads between trials of one otherwise (the first included)
  int back_gap = 64;        ///< steps on one thread before a trial of all, once a core is free
  int longest_gap = 8192;   ///< the gap between trials doubles while the choice stands, up to this
  double advantage = 0.05;  ///< the other count must be faster by this fraction to be chosen
};

/// Threads runnable on the whole machine now (`procs_running` of /proc/stat, this run's included), or -1
/// where that is not known.
inline int runnable_threads() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (f == nullptr) return -1;
  char line[256];
  int running = -1;
  while (std::fgets(line, sizeof line, f) != nullptr)
    if (std::sscanf(line, "procs_running %d", &running) == 1) break;
  std::fclose(f);
  return running;
}

class ThreadGovernor {
 public:
  /// `max_threads` the run may use; with 1 (or less) the governor never changes anything.
  explicit ThreadGovernor(int max_threads, ThreadGovernorSettings settings = {})
      : settings_(settings),
        max_(std::max(1, max_threads)),
        chosen_(max_),
        gap_(settings.quiet_gap),
        contended_gap_(settings.contended_gap) {}

  /// Starts on one thread (the machine is contended already); all are tried once a core is free.
  void start_on_one_thread() {
    if (max_ == 1) return;
    chosen_ = 1;
    chose_one_ = true;
    gap_ = settings_.back_gap;
  }

  /// The thread count of the next step.
  int threads() const { return probing_ ? other() : chosen_; }

  /// The wall time of the step just done (at `threads()`); `contended` when the machine had more runnable
  /// threads than the run during it (another process wants a core). On all threads a contended machine
  /// brings the next trial of one thread forward; on one thread all are tried again only once a core is free
  /// (or after the longest gap).
  void record(double seconds, bool contended = false) {
    if (max_ == 1) return;
    ++steps_;
    if (threads() == 1) ++steps_on_one_;
    if (probing_) {
      probe_.push_back(seconds);
      if (static_cast<int>(probe_.size()) < settings_.sample_steps) return;
      ++trials_;
      if (median(probe_) < (1 - settings_.advantage) * median(recent_)) {
        chosen_ = other();
        chose_one_ = chose_one_ || chosen_ == 1;
        ++switches_;
        // on one thread, look again soon: the load that made the switch may pass
        gap_ = chosen_ == 1 ? settings_.back_gap : settings_.quiet_gap;
        contended_gap_ = settings_.contended_gap;
      } else {
        gap_ = std::min(2 * gap_, settings_.longest_gap);
        contended_gap_ = std::min(2 * contended_gap_, settings_.longest_gap);
      }
      probing_ = false;
      probe_.clear();
      recent_.clear();
      since_trial_ = 0;
      return;
    }
    recent_.push_back(seconds);
    if (static_cast<int>(recent_.size()) > settings_.sample_steps) recent_.erase(recent_.begin());
    ++since_trial_;
    const bool due = chosen_ > 1
                         ? since_trial_ >= gap_ || (contended && since_trial_ >= contended_gap_)
                         : (!contended && since_trial_ >= gap_) || since_trial_ >= settings_.longest_gap;
    if (due && static_cast<int>(recent_.size()) == settings_.sample_steps) probing_ = true;
  }

  int max_threads() const { return max_; }
  long long trials() const { return trials_; }
  long long switches() const { return switches_; }
  /// Of the steps recorded, those run on one thread (the trials' included).
  long long steps_on_one_thread() const { return steps_on_one_; }
  long long steps() const { return steps_; }
  /// Whether it has chosen one thread at some time (not only tried it).
  bool chose_one_thread() const { return chose_one_; }

 private:
  int other() const { return chosen_ == 1 ? max_ : 1; }
  static double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }

  ThreadGovernorSettings settings_;
  int max_, chosen_;
  int gap_, contended_gap_;
  int since_trial_ = 0;
  bool probing_ = false, chose_one_ = false;
  std::vector<double> recent_, probe_;
  long long trials_ = 0, switches_ = 0, steps_on_one_ = 0, steps_ = 0;
};

}  // namespace mps
