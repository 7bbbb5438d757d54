#pragma once
/// A barrier for the threads of one OpenMP parallel region that spins on a shared counter. The CG iteration
/// passes six barriers; on two cores of the machines here `#pragma omp barrier` (GOMP's) costs 1.65 us and
/// this one 0.4 us, which should save about 3% of the Lobovsky dam break on 2 threads (67 ms of 2.1 s); its
/// solve stage measured 0.90 -> 0.86 s in interleaved runs (docs/performance.md).
#include <omp.h>

#include <atomic>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace mps {

class SpinBarrier {
 public:
  /// Sets the number of threads that meet at the barrier. Call it before any of them waits (from one thread,
  /// followed by an OpenMP barrier, or before the region starts).
  void reset(int threads) {
    threads_ = threads;
    arrived_.store(0, std::memory_order_relaxed);
  }

  /// Returns once every thread has called wait() as often as this one; what a thread wrote before its call is
  /// visible to all after theirs (release on arrival, acquire on leaving).
  void wait() {
    if (threads_ <= 1) return;
    const unsigned epoch = epoch_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      // the last to arrive: nobody can arrive again before the epoch moves on
      arrived_.store(0, std::memory_order_relaxed);
      epoch_.store(epoch + 1, std::memory_order_release);
      return;
    }
    // spin; yield the core after a while so that a preempted partner can run (an oversubscribed machine)
    for (long spins = 0; epoch_.load(std::memory_order_acquire) == epoch; ++spins) {
      if (spins < kSpinsBeforeYield)
        pause();
      else
        std::this_thread::yield();
    }
  }

 private:
  static constexpr long kSpinsBeforeYield = 20000;  // about 0.2 to 1 ms, far beyond a wait between passes
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }

  int threads_ = 1;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> epoch_{0};
};

/// Sets `barrier` for the threads of the enclosing parallel region; every thread of the region must call it.
inline void reset_in_region(SpinBarrier& barrier) {
#pragma omp masked
  barrier.reset(omp_get_num_threads());
#pragma omp barrier
}

}  // namespace mps
