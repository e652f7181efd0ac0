#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace heed {

// One long-lived thread that runs one job at a time: the per-camera workers
// of the pipeline's hot loop (issue 11), so no thread is created per frame.
// Post() hands it a job, Wait() blocks until the job is done and rethrows
// what it threw. Used from one owning thread; Post after Post without a
// Wait between them is a logic error.
class WorkerThread {
 public:
  WorkerThread();
  ~WorkerThread();
  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;

  void Post(std::function<void()> job);
  void Wait();

 private:
  void Loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> job_;
  bool busy_ = false;      // the worker has a job it has not finished
  bool unwaited_ = false;  // a job was posted and Wait() has not been called
  bool stop_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: starts after the state above exists
};

}  // namespace heed
