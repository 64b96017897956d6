// A fixed set of threads that run the tasks of one job at a time.
//
// run(tasks, fn) calls fn(0) .. fn(tasks - 1), each exactly once, spread over the pool's threads and the
// caller's, and returns when all are done (rethrowing the first exception a task threw). Results do not
// depend on the thread count when the tasks write disjoint outputs and the caller cuts the work by the data
// (the task count and each task's range), never by the number of threads: the host's parallel steps do so,
// so `--threads 1` and `--threads 8` give the same bits.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace lmhls {

class WorkerPool {
 public:
  // threads >= 1: threads - 1 workers are started; the caller of run() is the last.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }
  void run(int tasks, const std::function<void(int)>& fn);

 private:
  void work();
  void drain();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* fn_ = nullptr;
  int tasks_ = 0, next_ = 0, running_ = 0;
  long generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

// The machine's hardware threads (at least 1): the default of --threads.
int hardware_threads();

}  // namespace lmhls
