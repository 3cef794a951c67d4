#pragma once
// Samples beside the engine: a sample sink that collects each sample into a batch and returns,
// while a thread of its own hands the batches, in order, to the sinks behind it (timeseries.csv,
// run.h5's observables), which format and write them there. The engine waits only while the
// queue is full, and in drain() (a checkpoint, the end of the run).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "shaker/frame.hpp"
#include "shaker/simulation.hpp"  // CollisionCounts

namespace shaker {

class SampleThread final : public SampleSink {
 public:
  // A queued sample is an EnergySample and a CollisionCounts, about 200 bytes: the queue holds
  // at most kBatches batches of kBatch samples, 13 MB.
  static constexpr std::size_t kBatch = 1024, kBatches = 64;

  explicit SampleThread(std::vector<SampleSink*> sinks);
  ~SampleThread() override;  // the samples queued still reach the sinks (unless one failed)

  void sample(const EnergySample& e, const CollisionCounts& counts) override;  // throws what a sink threw
  // Waits until every sample so far has reached the sinks; throws the first failure.
  void drain();
  double seconds() const;  // on the thread, in the sinks

 private:
  struct Sample {
    EnergySample energies;
    CollisionCounts counts;
  };
  void hand_over();  // the batch being filled, to the thread
  void work();

  std::vector<SampleSink*> sinks_;
  std::vector<Sample> filling_;  // the engine's side
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<Sample>> queue_;
  bool busy_ = false, stopping_ = false;  // the thread holds a batch; no more will come
  std::exception_ptr failure_;
  double seconds_ = 0;
  std::thread worker_;
};

}  // namespace shaker
