// The library's one way to run work in parallel: a pool of TBB worker
// threads that hands out indices 0..n-1 in order, one at a time, to whichever
// thread is free (dynamic scheduling, so tasks of very different lengths keep
// every thread busy to the end). Results are deterministic when each task
// writes only its own slot: which thread ran a task never matters.
#pragma once

#include <functional>
#include <memory>

namespace tetrabot {

// A fixed number of worker threads, kept between calls (a batch evaluator
// calls For once per generation; making threads each time would cost more
// than a short batch).
class Workers {
 public:
  // threads > 0: that many; 0: one per core (TBB's default concurrency).
  // TBB runs at most its global limit at once (by default the cores this
  // process may use), so a count above the cores gives no more parallelism.
  // Throws std::invalid_argument for threads < 0.
  explicit Workers(int threads);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  int threads() const { return threads_; }

  // Runs task(0) .. task(n - 1), each once, and returns when all are done.
  // Indices are handed out in increasing order. If tasks throw, no further
  // index is handed out, the running ones finish, and the first exception is
  // rethrown here.
  void For(int n, const std::function<void(int)>& task);

 private:
  struct Arena;
  int threads_;
  std::unique_ptr<Arena> arena_;
};

// Workers(threads).For(n, task): for one-off parallel loops.
void ParallelFor(int n, int threads, const std::function<void(int)>& task);

// The number of threads `threads` means: itself if > 0, else one per core.
int ResolveThreads(int threads);

}  // namespace tetrabot
