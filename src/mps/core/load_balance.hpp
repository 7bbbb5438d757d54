#pragma once
/// The threads' shares of each parallel loop, adapted to the time each thread measures on its part.
///
/// A static split gives every thread the same number of items, so a loop lasts as long as its slowest
/// thread. Two things make the parts unequal: the work per item differs along the range (dummy particles do
/// little, the water column of a dam break has more neighbours than its surge), and the cores of a shared
/// machine are not equally fast (on the 2-vCPU machines here one vCPU ran streaming and gather loops 10 to
/// 45% slower than the other for minutes at a time, from a busy sibling on the host; desktop CPUs mix fast
/// and slow cores by design). So every loop site keeps its own `LoadBalance`: each thread times its part of
/// the loop (`record`), and before the next run of the same loop `prepare` moves each share towards the
/// thread's measured speed (its fraction of the work over its busy seconds), normalised, so that the threads
/// finish together. A thread's range is contiguous and moves little from one run of a loop to the next, so
/// its items stay in its core's cache. Results never depend on the shares: every loop that uses them writes
/// per item, and floating-point sums over items are added in fixed blocks (`ordered_sum` in parallel.hpp).
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <utility>
#include <vector>

#include "mps/core/types.hpp"

namespace mps {

/// What the loops' shares came to over a run: each thread's share of the timed loop work, weighted by time.
/// Like the shares, it is changed from serial code only.
class BalanceReport {
 public:
  void reset() {
    weighted_.clear();
    seconds_ = 0;
  }
  /// A loop's shares were in force for `seconds` of its threads' busy time.
  void add(const std::vector<double>& shares, double seconds) {
    if (weighted_.size() != shares.size()) weighted_.assign(shares.size(), 0.0), seconds_ = 0;
    for (std::size_t t = 0; t < shares.size(); ++t) weighted_[t] += shares[t] * seconds;
    seconds_ += seconds;
  }
  /// The time-weighted mean shares (empty before any loop was balanced).
  std::vector<double> mean_shares() const {
    std::vector<double> mean(weighted_);
    for (double& s : mean) s /= seconds_ > 0 ? seconds_ : 1;
    return mean;
  }

 private:
  std::vector<double> weighted_;
  double seconds_ = 0;
};

/// The report of the process's loops, and whether they adapt (`mps run --static-split` turns it off).
inline BalanceReport& balance_report() {
  static BalanceReport report;
  return report;
}
inline std::atomic<bool>& adaptive_shares() {
  static std::atomic<bool> on{true};
  return on;
}

class LoadBalance {
 public:
  using Clock = std::chrono::steady_clock;

  /// Equal shares for `threads` threads, and no measurement yet.
  void reset(int threads) {
    threads = std::max(1, threads);
    share_.assign(threads, 1.0 / threads);
    busy_.assign(threads, {});
    updates_ = 0;
    balanced_ = false;
    bounds();
  }

  /// Before a region of `threads` threads (serial code): equal shares for a new thread count, otherwise
  /// `update` from the timings of the last runs of the loop.
  void prepare(int threads) {
    if (threads != this->threads() || (balanced_ && !adaptive_shares()))
      reset(threads);
    else
      update();
  }

  int threads() const { return static_cast<int>(share_.size()); }

  /// The range [begin, end) of [0, n) for thread t of a region of `threads` threads: the static split of
  /// `static_split` until the shares have moved, then the cut at the shares (only when the region has the
  /// thread count the shares were made for). The ranges of the threads are contiguous and in thread order.
  std::pair<Index, Index> chunk(Index n, int t, int threads) const {
    if (!balanced_ || threads != this->threads()) return static_split(n, t, threads);
    const auto at = [&](int k) { return static_cast<Index>(static_cast<double>(n) * bound_[k] + 0.5); };
    return {t == 0 ? 0 : at(t), t + 1 == threads ? n : at(t + 1)};
  }

  /// GCC's schedule(static) split: the first n % threads threads take one item more.
  static std::pair<Index, Index> static_split(Index n, int t, int threads) {
    const Index q = n / threads, r = n % threads;
    const Index begin = t * q + std::min<Index>(t, r);
    return {begin, begin + q + (t < r ? 1 : 0)};
  }

  /// Thread t spent `seconds` on its part of a loop (called by the thread itself, inside the region).
  void record(int t, double seconds) {
    if (t < threads()) busy_[t].seconds += seconds;
  }

  /// Between regions: each share moves a third of the way towards the thread's measured speed (the fraction
  /// of the work it had over its busy seconds) over the sum of all speeds, once the threads have been timed
  /// for at least `kMinSeconds` together. `work` is each thread's fraction of the work where it differs from
  /// its share (a loop cut into a few blocks); by default the shares. A thread that had no timed work shows
  /// no speed, and the shares then move towards equal ones. No share falls below `kMinShare` of the equal
  /// share. At the shares' fixed point every thread has the same busy time.
  void update(const std::vector<double>* work = nullptr) {
    const int n = threads();
    if (n < 2 || !adaptive_shares()) return;
    double total = 0;
    for (const auto& b : busy_) total += b.seconds;
    if (total < kMinSeconds) return;
    const std::vector<double>& done = work != nullptr && static_cast<int>(work->size()) == n ? *work : share_;
    std::vector<double> speed(n);
    double speeds = 0;
    bool measured = true;
    for (int t = 0; t < n; ++t) {
      measured = measured && busy_[t].seconds > 0 && done[t] > 0;
      speed[t] = measured ? done[t] / busy_[t].seconds : 0;
      speeds += speed[t];
    }
    if (!measured)  // a thread without timed work shows no speed: move towards equal shares
      std::fill(speed.begin(), speed.end(), 1.0), speeds = n;
    balance_report().add(done, total);
    // the mixed shares add up to one; where one falls below the least share, all are pulled towards the
    // equal share just enough to lift it there
    const double least = kMinShare / n;
    double lowest = 1;
    for (int t = 0; t < n; ++t) {
      share_[t] = (1 - kGain) * share_[t] + kGain * speed[t] / speeds;
      lowest = std::min(lowest, share_[t]);
    }
    if (lowest < least)
      for (double& s : share_) s = least + (s - lowest) * (1 - n * least) / (1 - n * lowest);
    for (auto& b : busy_) b.seconds = 0;
    ++updates_;
    balanced_ = true;
    bounds();
  }

  /// The shares in force.
  const std::vector<double>& shares() const { return share_; }
  long long updates() const { return updates_; }

  static constexpr double kMinSeconds = 1e-4;
  static constexpr double kGain = 1.0 / 3;
  static constexpr double kMinShare = 0.25;  ///< the least share, as a fraction of the equal share

 private:
  struct alignas(64) Busy {  // one cache line per thread: the threads add to their own only
    double seconds = 0;
  };

  void bounds() {
    bound_.assign(share_.size() + 1, 0.0);
    for (std::size_t t = 0; t < share_.size(); ++t) bound_[t + 1] = bound_[t] + share_[t];
    bound_.back() = 1.0;
  }

  std::vector<double> share_{1.0}, bound_{0.0, 1.0};
  std::vector<Busy> busy_{Busy{}};
  long long updates_ = 0;
  bool balanced_ = false;
};

/// Times the part of a loop that the calling thread runs and records it in `balance` when it ends.
class BusyTimer {
 public:
  BusyTimer(LoadBalance& balance, int thread, bool active)
      : balance_(balance), thread_(thread), active_(active) {
    if (active_) start_ = LoadBalance::Clock::now();
  }
  ~BusyTimer() {
    if (active_)
      balance_.record(thread_, std::chrono::duration<double>(LoadBalance::Clock::now() - start_).count());
  }
  BusyTimer(const BusyTimer&) = delete;
  BusyTimer& operator=(const BusyTimer&) = delete;

 private:
  LoadBalance& balance_;
  LoadBalance::Clock::time_point start_{};
  int thread_;
  bool active_;
};

}  // namespace mps
