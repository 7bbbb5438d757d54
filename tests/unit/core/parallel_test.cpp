#include <gtest/gtest.h>

#include <omp.h>

#include <random>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_set.hpp"
#include "mps/core/spin_barrier.hpp"

namespace {

/// Runs f on 1 and then on 2 threads and restores the thread count.
template <class F>
void on_one_and_two_threads(F&& f) {
  const int before = mps::thread_count();
  for (int threads : {1, 2}) {
    mps::set_thread_count(threads);
    f(threads);
  }
  mps::set_thread_count(before);
}

}  // namespace

TEST(Parallel, StaticChunksCoverTheRangeInOrder) {
  for (mps::Index n : {0, 1, 5, 64, 1001})
    for (int threads : {1, 2, 3, 8}) {
      mps::Index next = 0;
      for (int t = 0; t < threads; ++t) {
        const auto [begin, end] = mps::static_chunk(n, t, threads);
        EXPECT_EQ(begin, next);
        EXPECT_LE(end - begin, n / threads + 1);
        EXPECT_GE(end - begin, n / threads);
        next = end;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(Parallel, GroupByKeyIsAStableCountingSortOnAnyNumberOfThreads) {
  // large enough for the threaded path; the keys in random order with empty keys in between
  std::mt19937 random(7);
  std::vector<mps::Index> key(20000);
  for (auto& k : key) k = static_cast<mps::Index>(random() % 3000) * 2;
  const mps::Index n_keys = 6001;
  on_one_and_two_threads([&](int threads) {
    std::vector<mps::Index> start, order;
    mps::group_by_key(key, n_keys, start, order);
    ASSERT_EQ(start.size(), static_cast<std::size_t>(n_keys + 1));
    ASSERT_EQ(start.back(), static_cast<mps::Index>(key.size()));
    std::vector<int> seen(key.size(), 0);
    for (mps::Index k = 0; k < n_keys; ++k)
      for (mps::Index at = start[k]; at < start[k + 1]; ++at) {
        const mps::Index item = order[at];
        ASSERT_EQ(key[item], k) << threads << " threads";
        if (at > start[k]) {
          EXPECT_LT(order[at - 1], item) << "items of a key out of order";
        }
        ++seen[item];
      }
    for (int s : seen) ASSERT_EQ(s, 1);
  });
}

TEST(Parallel, SpinBarrierSeparatesThePhasesOfARegion) {
  // every thread writes its phase number, waits, then checks that all others wrote the same phase; a
  // barrier that lets a thread through early makes some thread see the previous phase
  const int threads = 2, phases = 20000;
  mps::SpinBarrier barrier;
  std::vector<int> written(threads * 16, -1);
  int failures = 0;
#pragma omp parallel num_threads(threads) reduction(+ : failures)
  {
    mps::reset_in_region(barrier);
    const int t = omp_get_thread_num(), n = omp_get_num_threads();
    for (int phase = 0; phase < phases; ++phase) {
      written[t * 16] = phase;
      barrier.wait();
      for (int u = 0; u < n; ++u) failures += written[u * 16] != phase;
      barrier.wait();
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(ParticleSet, RetireIfMovesTheLeavingParticlesBehindAndKeepsTheOthersInOrder) {
  on_one_and_two_threads([](int threads) {
    mps::ParticleSet<2> p;
    for (int i = 0; i < 10; ++i) p.add({static_cast<mps::Real>(i), 0}, mps::ParticleKind::fluid);
    EXPECT_EQ(p.retire_if([](mps::Index) { return false; }), 0) << threads << " threads";
    EXPECT_EQ(p.n_active(), 10);
    EXPECT_EQ(p.retire_if([&](mps::Index i) { return p.position[i].x() == 3 || p.position[i].x() == 7; }), 2);
    ASSERT_EQ(p.n_active(), 8);
    const std::vector<std::uint32_t> ids(p.id.begin(), p.id.end());
    EXPECT_EQ(ids, (std::vector<std::uint32_t>{0, 1, 2, 4, 5, 6, 8, 9, 3, 7}));
  });
}
