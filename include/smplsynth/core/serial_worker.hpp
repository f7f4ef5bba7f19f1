// A thread that runs tasks one at a time in submission order, so that one stage of a pipeline
// (writing files, say) overlaps the next item's making. A task's exception stops the worker and
// is rethrown by the next call on the worker from the submitting thread.
#pragma once
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace smplsynth {

class SerialWorker {
 public:
  SerialWorker();
  // Waits for the tasks submitted so far (their errors are dropped: call finish() to see them).
  ~SerialWorker();
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;

  void submit(std::function<void()> task);
  // Blocks until at most `count` submitted tasks are unfinished; rethrows a task's error.
  void wait_until_at_most(std::size_t count);
  // wait_until_at_most(0).
  void finish() { wait_until_at_most(0); }

 private:
  void run();
  void rethrow_locked();
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::function<void()>> tasks_;
  std::size_t unfinished_ = 0;
  std::exception_ptr error_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace smplsynth
