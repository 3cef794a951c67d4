// The writer thread: samples reach the sinks behind it in order, on its thread, all of them by
// drain(); a sink's failure comes back to the engine's side.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <thread>
#include <vector>

#include "io/sample_thread.hpp"

using namespace shaker;

namespace {

class Recorder final : public SampleSink {
 public:
  explicit Recorder(long fail_at = -1) : fail_at_(fail_at) {}
  void sample(const EnergySample& e, const CollisionCounts& c) override {
    if (static_cast<long>(times.size()) == fail_at_) throw std::runtime_error("cannot write 'x.csv' (disk full?)");
    times.push_back(e.time);
    pairs.push_back(c.pair);
    on = std::this_thread::get_id();
  }
  std::vector<double> times;
  std::vector<std::uint64_t> pairs;
  std::thread::id on;

 private:
  long fail_at_;
};

EnergySample at(double t) {
  EnergySample e;
  e.time = t;
  return e;
}

}  // namespace

TEST_CASE("the writer thread hands every sample, in order, to each sink, on its own thread", "[io]") {
  Recorder a, b;
  SampleThread thread({&a, &b});
  const long n = 3 * static_cast<long>(SampleThread::kBatch) + 17;  // whole batches and a part
  CollisionCounts c;
  for (long k = 0; k < n; ++k) {
    c.pair = static_cast<std::uint64_t>(k);
    thread.sample(at(0.05 * k), c);
  }
  thread.drain();
  for (const Recorder* r : {&a, &b}) {
    REQUIRE(r->times.size() == static_cast<std::size_t>(n));
    for (long k = 0; k < n; ++k) {
      REQUIRE(r->times[k] == 0.05 * k);
      REQUIRE(r->pairs[k] == static_cast<std::uint64_t>(k));
    }
    CHECK(r->on != std::this_thread::get_id());
  }
  thread.drain();  // nothing new: returns
  CHECK(a.times.size() == static_cast<std::size_t>(n));
  CHECK(thread.seconds() >= 0.0);
}

TEST_CASE("a sink's failure on the writer thread is thrown on the engine's side, and stops the writing", "[io]") {
  Recorder failing(100), fine;
  SampleThread thread({&fine, &failing});
  const CollisionCounts c;
  // The failure comes back at a later hand-over or at drain(), whichever comes first.
  bool thrown = false;
  try {
    for (long k = 0; k < 100 * static_cast<long>(SampleThread::kBatch); ++k) thread.sample(at(k), c);
    thread.drain();
  } catch (const std::runtime_error& e) {
    thrown = true;
    CHECK(std::string(e.what()).find("x.csv") != std::string::npos);
  }
  REQUIRE(thrown);
  CHECK_THROWS_AS(thread.drain(), std::runtime_error);  // and again: the first failure stands
  CHECK(failing.times.size() == 100);
  // The batch it failed in is not finished, and no later batch is written.
  CHECK(fine.times.size() <= SampleThread::kBatch);
}
