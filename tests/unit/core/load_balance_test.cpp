#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mps/core/load_balance.hpp"
#include "mps/core/parallel.hpp"

namespace {

/// Feeds `balance` busy times of threads whose speeds are `speed` (work per second), as if each had done its
/// share of the work, and updates it `rounds` times.
void feed(mps::LoadBalance& balance, const std::vector<double>& speed, int rounds) {
  for (int k = 0; k < rounds; ++k) {
    for (int t = 0; t < balance.threads(); ++t) balance.record(t, balance.shares()[t] / speed[t]);
    balance.update();
  }
}

/// Sets the process's thread count for a test and restores it (with equal shares) afterwards.
class Threads {
 public:
  explicit Threads(int n) : before_(mps::thread_count()) { mps::set_thread_count(n); }
  ~Threads() { mps::set_thread_count(before_); }
  Threads(const Threads&) = delete;
  Threads& operator=(const Threads&) = delete;

 private:
  int before_;
};

}  // namespace

TEST(LoadBalance, SharesConvergeToTheThreadsSpeeds) {
  mps::LoadBalance balance;
  balance.reset(2);
  EXPECT_EQ(balance.updates(), 0);
  feed(balance, {1.0, 3.0}, 40);  // thread 0 three times slower: it should get a quarter
  EXPECT_NEAR(balance.shares()[0], 0.25, 1e-6);
  EXPECT_NEAR(balance.shares()[1], 0.75, 1e-6);
  // the busy times are then equal: share / speed
  EXPECT_NEAR(balance.shares()[0] / 1.0, balance.shares()[1] / 3.0, 1e-6);
  feed(balance, {1.0, 1.0}, 40);  // and back when the threads are equal again
  EXPECT_NEAR(balance.shares()[0], 0.5, 1e-6);
  // no share falls below a quarter of the equal share, and they add up to one
  balance.reset(4);
  feed(balance, {1.0, 100.0, 100.0, 100.0}, 60);
  double sum = 0;
  for (double s : balance.shares()) sum += s;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GE(balance.shares()[0], 0.25 / 4 * (1 - 1e-12));
  EXPECT_LT(balance.shares()[0], 0.25 / 4 * 1.01);
}

TEST(LoadBalance, TooLittleTimedWorkLeavesTheSharesAlone) {
  mps::LoadBalance balance;
  balance.reset(2);
  balance.record(0, 1e-6);
  balance.record(1, 3e-6);
  balance.update();
  EXPECT_EQ(balance.updates(), 0);
  EXPECT_EQ(balance.shares()[0], 0.5);
  // a thread with no timed work shows no speed: the shares move towards equal ones
  balance.reset(2);
  feed(balance, {1.0, 3.0}, 40);
  balance.record(0, 1.0);
  balance.update();
  EXPECT_EQ(balance.updates(), 41);
  EXPECT_NEAR(balance.shares()[0], 0.25 + (0.5 - 0.25) / 3, 1e-6);
  // with --static-split the shares go back to equal at the next run of the loop, and stay there
  mps::adaptive_shares() = false;
  balance.prepare(2);
  feed(balance, {1.0, 3.0}, 10);
  mps::adaptive_shares() = true;
  EXPECT_EQ(balance.updates(), 0);
  EXPECT_EQ(balance.chunk(1001, 0, 2), mps::LoadBalance::static_split(1001, 0, 2));
}

TEST(LoadBalance, ChunksAtAnySharesCoverTheRangeInThreadOrder) {
  mps::LoadBalance balance;
  for (int threads : {2, 3, 8}) {
    balance.reset(threads);
    std::vector<double> speed(threads);
    for (int t = 0; t < threads; ++t) speed[t] = 1.0 + 2.0 * t;
    feed(balance, speed, 30);
    for (mps::Index n : {0, 1, 5, 64, 1001}) {
      mps::Index next = 0;
      for (int t = 0; t < threads; ++t) {
        const auto [begin, end] = balance.chunk(n, t, threads);
        EXPECT_EQ(begin, next);
        EXPECT_LE(begin, end);
        next = end;
      }
      EXPECT_EQ(next, n);
    }
    // a region with another thread count gets the static split
    EXPECT_EQ(balance.chunk(1001, 0, threads + 1), mps::LoadBalance::static_split(1001, 0, threads + 1));
  }
}

TEST(LoadBalance, LoopsVisitEveryItemOnceAtAnyShares) {
  const mps::Index n = 100000;
  Threads two(2);
  mps::LoadBalance balance;
  for (const std::vector<double>& speed : std::vector<std::vector<double>>{{1, 1}, {1, 3}, {5, 1}}) {
    balance.reset(2);
    feed(balance, speed, 30);
    const std::vector<double> shares = balance.shares();
    std::vector<int> seen(n, 0);
    mps::Index covered = 0;
    const int threads = mps::parallel_chunks(balance, n, [&](mps::Index begin, mps::Index end, int) {
      for (mps::Index i = begin; i < end; ++i) ++seen[i];
#pragma omp atomic
      covered += end - begin;
    });
    EXPECT_EQ(covered, n);
    for (mps::Index i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << i;
    if (threads == 2) {  // the cut is at the shares in force
      EXPECT_NEAR(static_cast<double>(balance.chunk(n, 0, 2).second) / n, shares[0], 1e-4);
    }
  }
}

TEST(LoadBalance, OrderedSumAddsFixedBlocksInOrderOnAnyNumberOfThreads) {
  // 100 000 terms of very different sizes: the sum depends on the order of the additions
  const mps::Index n = 100000;
  std::vector<double> term(n);
  for (mps::Index i = 0; i < n; ++i) term[i] = std::sin(0.37 * i) * std::pow(10.0, (i % 13) - 6);
  double reference = 0;
  for (mps::Index b = 0; b * mps::kOrderedSumBlock < n; ++b) {
    double s = 0;
    for (mps::Index i = b * mps::kOrderedSumBlock; i < std::min(n, (b + 1) * mps::kOrderedSumBlock); ++i)
      s += term[i];
    reference += s;
  }
  for (int threads : {1, 2}) {
    Threads count(threads);
    for (int k = 0; k < 5; ++k)  // the call site's shares move between calls
      EXPECT_EQ(mps::ordered_sum<double>(n, [&](mps::Index i) { return term[i]; }), reference) << threads;
    EXPECT_EQ(mps::parallel_sum<mps::Index>(n, [](mps::Index i) { return i % 7; }), 299995);
    EXPECT_EQ(mps::parallel_max<mps::Index>(n, -1, [&](mps::Index i) { return (i * 7919) % n; }), n - 1);
  }
}

TEST(LoadBalance, ParallelLoopsTimeEachThreadsPart) {
  Threads two(2);
  if (omp_get_max_threads() < 2) GTEST_SKIP() << "one thread only";
  mps::LoadBalance balance;
  balance.reset(2);
  // enough work for both threads to be timed (kMinSeconds together): the next run of the loop updates
  std::vector<double> out(200000);
  mps::parallel_chunks(balance, static_cast<mps::Index>(out.size()),
                       [&](mps::Index begin, mps::Index end, int) {
                         for (mps::Index i = begin; i < end; ++i) {
                           double x = static_cast<double>(i);
                           for (int k = 0; k < 40; ++k) x = std::sqrt(x + k);
                           out[i] = x;
                         }
                       });
  balance.prepare(2);
  EXPECT_EQ(balance.updates(), 1);
  EXPECT_GT(balance.shares()[0], 0.0);
  EXPECT_GT(balance.shares()[1], 0.0);
  // a new thread count starts from equal shares
  balance.prepare(3);
  EXPECT_EQ(balance.updates(), 0);
  EXPECT_EQ(balance.chunk(99, 1, 3), mps::LoadBalance::static_split(99, 1, 3));
}
