#include "smplsynth/core/serial_worker.hpp"

namespace smplsynth {

SerialWorker::SerialWorker() : thread_([this] { run(); }) {}

SerialWorker::~SerialWorker() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return unfinished_ == 0 || error_; });
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void SerialWorker::run() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return stopping_ || (!tasks_.empty() && !error_); });
      if (stopping_) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    std::exception_ptr error;
    try {
      task();
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      --unfinished_;
      if (error && !error_) error_ = error;
      // After a failure the queued tasks are dropped: they depend on the one that failed.
      if (error_) {
        unfinished_ -= tasks_.size();
        tasks_.clear();
      }
    }
    changed_.notify_all();
  }
}

void SerialWorker::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void SerialWorker::submit(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    rethrow_locked();
    tasks_.push_back(std::move(task));
    ++unfinished_;
  }
  changed_.notify_all();
}

void SerialWorker::wait_until_at_most(std::size_t count) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return unfinished_ <= count || error_; });
  rethrow_locked();
}

}  // namespace smplsynth
