#include "tetrabot/common/parallel.h"

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>

namespace tetrabot {

struct Workers::Arena {
  explicit Arena(int n) : arena(n) {}
  tbb::task_arena arena;
};

int ResolveThreads(int threads) {
  if (threads < 0) throw std::invalid_argument("threads: must be >= 0 (0: one per core)");
  return threads > 0 ? threads : std::max(1, tbb::info::default_concurrency());
}

Workers::Workers(int threads)
    : threads_(ResolveThreads(threads)), arena_(std::make_unique<Arena>(threads_)) {}

Workers::~Workers() = default;

void Workers::For(int n, const std::function<void(int)>& task) {
  if (n <= 0) return;
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  // each of k loops pulls the next index until none is left; TBB runs the
  // loops on the arena's threads (the caller's thread is one of them)
  auto loop = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(n);
      }
    }
  };
  const int k = std::min(threads_, n);
  if (k == 1) {
    loop();
  } else {
    arena_->arena.execute([&] {
      tbb::parallel_for(
          0, k, [&](int) { loop(); }, tbb::simple_partitioner());
    });
  }
  if (error) std::rethrow_exception(error);
}

void ParallelFor(int n, int threads, const std::function<void(int)>& task) {
  Workers(std::min(ResolveThreads(threads), std::max(n, 1))).For(n, task);
}

}  // namespace tetrabot
