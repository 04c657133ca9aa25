#include "parallel.h"

#include <chrono>

namespace formbench::milp::detail {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// A worker spins this long for the next loop before it sleeps: the search's loops come every
// few tens of microseconds, and waking a sleeping thread takes about as long as a child LP.
constexpr std::chrono::microseconds kSpinFor{200};

// Whether this thread is inside a loop's call (a nested run() runs inline).
thread_local bool in_loop = false;

}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { worker_main(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    ++gen_;
    state_.store(pack(gen_, 0));
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::work(std::uint32_t gen, const std::function<void(int)>* fn, int n) {
  for (;;) {
    std::uint64_t v = state_.load();
    if (static_cast<std::uint32_t>(v >> 32) != gen) return;
    const std::uint32_t k = static_cast<std::uint32_t>(v);
    if (k >= static_cast<std::uint32_t>(n)) return;
    if (!state_.compare_exchange_weak(v, v + 1)) continue;
    try {
      in_loop = true;
      (*fn)(static_cast<int>(k));
      in_loop = false;
    } catch (...) {
      in_loop = false;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    done_.fetch_add(1);
  }
}

void WorkerPool::worker_main() {
  std::uint32_t seen = 0;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int spins = 0; static_cast<std::uint32_t>(state_.load() >> 32) == seen; ++spins) {
      cpu_relax();
      if ((spins & 255) == 255 && std::chrono::steady_clock::now() - t0 > kSpinFor) break;
    }
    const std::function<void(int)>* fn = nullptr;
    int n = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (gen_ == seen && !quit_) {
        ++sleepers_;
        wake_.wait(lock, [&] { return gen_ != seen || quit_; });
        --sleepers_;
      }
      if (quit_) return;
      seen = gen_;
      fn = fn_;
      n = n_;
    }
    work(seen, fn, n);
  }
}

void WorkerPool::run(int n, const std::function<void(int)>& fn) {
  if (workers_.empty() || n <= 1 || in_loop) {
    for (int k = 0; k < n; ++k) fn(k);
    return;
  }
  std::uint32_t gen = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = &fn;
    n_ = n;
    gen = ++gen_;
    done_.store(0);
    error_ = nullptr;
    state_.store(pack(gen, 0));
    if (sleepers_ > 0) wake_.notify_all();
  }
  work(gen, &fn, n);
  for (int spins = 0; done_.load() < n; ++spins) {
    cpu_relax();
    if ((spins & 1023) == 1023) std::this_thread::yield();
  }
  std::exception_ptr e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(e, error_);
  }
  if (e) std::rethrow_exception(e);
}

}  // namespace formbench::milp::detail
