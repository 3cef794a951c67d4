#include "io/sample_thread.hpp"

#include <chrono>
#include <utility>

namespace shaker {

SampleThread::SampleThread(std::vector<SampleSink*> sinks) : sinks_(std::move(sinks)) {
  filling_.reserve(kBatch);
  worker_ = std::thread([this] { work(); });
}

SampleThread::~SampleThread() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void SampleThread::sample(const EnergySample& e, const CollisionCounts& counts) {
  filling_.push_back({e, counts});
  if (filling_.size() >= kBatch) hand_over();
}

void SampleThread::hand_over() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kBatches || failure_; });
  if (failure_) std::rethrow_exception(failure_);
  queue_.push_back(std::move(filling_));
  filling_ = {};
  filling_.reserve(kBatch);
  lock.unlock();
  changed_.notify_all();
}

void SampleThread::drain() {
  if (!filling_.empty()) hand_over();
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && !busy_) || failure_; });
  if (failure_) std::rethrow_exception(failure_);
}

double SampleThread::seconds() const {
  std::lock_guard lock(mutex_);
  return seconds_;
}

void SampleThread::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, and nothing left
    std::vector<Sample> batch = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    const bool failed = static_cast<bool>(failure_);
    lock.unlock();
    changed_.notify_all();  // room in the queue
    const auto start = std::chrono::steady_clock::now();
    std::exception_ptr failure;
    if (!failed) {
      try {
        for (const Sample& s : batch)
          for (SampleSink* sink : sinks_) sink->sample(s.energies, s.counts);
      } catch (...) {
        failure = std::current_exception();
      }
    }
    const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    lock.lock();
    seconds_ += spent;
    busy_ = false;
    if (failure && !failure_) failure_ = failure;
    changed_.notify_all();
  }
}

}  // namespace shaker
