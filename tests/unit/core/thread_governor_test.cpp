// The thread governor keeps all threads when they are faster, moves to one when one is faster (a busy
// machine), and comes back when the load passes.
#include <gtest/gtest.h>

#include "mps/core/thread_governor.hpp"

namespace mps {
namespace {

/// Runs `steps` steps of a machine on which a step takes seconds(threads).
template <class Speed>
void run(ThreadGovernor& g, int steps, Speed seconds, bool contended = false) {
  for (int s = 0; s < steps; ++s) g.record(seconds(g.threads()), contended);
}

/// A step's seconds on a quiet machine (two threads faster) and on a busy one (one thread faster).
double quiet(int threads) {
  return threads == 2 ? 1.0 : 1.8;
}
double busy(int threads) {
  return threads == 2 ? 2.6 : 1.0;
}

TEST(ThreadGovernor, AQuietMachineKeepsAllThreadsAndTriesOneRarely) {
  ThreadGovernor g(2);
  run(g, 20000, quiet);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 0);
  EXPECT_FALSE(g.chose_one_thread());
  EXPECT_GT(g.trials(), 0);
  // the trials cost under 2% of the steps (the gap doubles while the choice stands)
  EXPECT_LT(static_cast<double>(g.steps_on_one_thread()) / g.steps(), 0.02);
}

TEST(ThreadGovernor, ABusyMachineMovesToOneThreadSoonAndBackWhenTheLoadPasses) {
  ThreadGovernor g(2);
  run(g, 1000, busy, true);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.switches(), 1);
  EXPECT_TRUE(g.chose_one_thread());
  // 12 steps on two, then one thread: no trial of two while the other core stays busy
  EXPECT_EQ(g.steps_on_one_thread(), 1000 - 12);
  run(g, 20000, quiet);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 2);
}

TEST(ThreadGovernor, WithoutTheHintAQuietGapPasses) {
  // a machine that does not say it is contended: the first trial comes after the quiet gap
  ThreadGovernor g(2);
  run(g, 2000, busy);
  EXPECT_EQ(g.steps_on_one_thread(), 0);
  run(g, 100, busy);
  EXPECT_EQ(g.threads(), 1);
  // and on one thread all are tried again after the back gap: still slower, so it stays on one
  run(g, 1000, busy);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_GT(g.trials(), 2);
}

TEST(ThreadGovernor, AContendedMachineOnWhichAllThreadsStillWinKeepsThem) {
  ThreadGovernor g(2);
  run(
      g, 20000, [](int threads) { return threads == 2 ? 1.0 : 1.5; }, true);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 0);
  // the trials' gap doubles as for a quiet machine
  EXPECT_LT(static_cast<double>(g.steps_on_one_thread()) / g.steps(), 0.02);
}

TEST(ThreadGovernor, OutlyingStepsDoNotDecide) {
  // one step in fifty takes thirty times as long at either count (a snapshot, a list rebuild), with trials
  // every few dozen steps (a contended machine): the medians still see that two threads are faster, where
  // means of the same samples would move to one thread
  ThreadGovernor g(2);
  int s = 0;
  run(
      g, 20000, [&](int threads) { return quiet(threads) * (++s % 50 == 0 ? 30 : 1); }, true);
  EXPECT_EQ(g.switches(), 0);
  EXPECT_EQ(g.threads(), 2);
}

TEST(ThreadGovernor, StartedOnOneThreadItTriesAllOnceACoreIsFree) {
  ThreadGovernor g(2);
  g.start_on_one_thread();
  run(g, 500, busy, true);
  EXPECT_EQ(g.steps_on_one_thread(), 500);
  run(g, 200, quiet);
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 1);
}

TEST(ThreadGovernor, OneThreadNeverChanges) {
  ThreadGovernor g(1);
  g.start_on_one_thread();
  run(
      g, 1000, [](int) { return 1.0; }, true);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.trials(), 0);
}

}  // namespace
}  // namespace mps
