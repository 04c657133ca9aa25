// Worker threads for the search's independent work (issue 13): the nodes of a batch of the tree
// search (search.cc), the searches of the cluster bounds (cluster_cuts.cc).
//
// Determinism: a loop run on the pool computes fn(k) for every k, each exactly once, and the
// caller combines the results in k's order afterwards. Which thread ran which k does not show
// in the results as long as fn(k) writes only its own outputs and reads state that no other
// iteration changes (the dual simplex keeps its buffers per thread, dual_simplex.cc), so the
// search is the same, bit for bit, with any number of threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace formbench::milp::detail {

class WorkerPool {
 public:
  // threads - 1 worker threads (the calling thread is the other one); 1: none, every loop runs
  // on the calling thread.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs fn(k) for every k in [0, n) on the calling thread and the workers; returns when every
  // call has returned. An exception thrown by a call is rethrown here (the first one; the other
  // calls still run). A run() inside a call (on any pool) runs its loop on that thread alone.
  void run(int n, const std::function<void(int)>& fn);

 private:
  // The loop's state: the generation (high 32 bits) and the next unclaimed index (low 32 bits),
  // so that a claim is made only for the generation whose loop the claimant read.
  static std::uint64_t pack(std::uint32_t gen, std::uint32_t next) {
    return (static_cast<std::uint64_t>(gen) << 32) | next;
  }
  // Claims and runs indices of generation gen until none is left.
  void work(std::uint32_t gen, const std::function<void(int)>* fn, int n);
  void worker_main();

  std::vector<std::thread> workers_;
  std::atomic<std::uint64_t> state_{0};
  std::atomic<int> done_{0};  // calls of the current generation that have returned
  std::mutex mutex_;          // guards fn_, n_, gen_, sleepers_, quit_, error_
  std::condition_variable wake_;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::uint32_t gen_ = 0;
  int sleepers_ = 0;
  bool quit_ = false;
  std::exception_ptr error_;
};

}  // namespace formbench::milp::detail
