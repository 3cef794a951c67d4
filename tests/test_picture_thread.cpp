// The picture thread: frames handed over are copies, drawn in order on a thread of their own
// (where the sink is also made and destroyed), within a bounded queue; failures come back.
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <fstream>

#include "helpers.hpp"
#include "pictures/picture_thread.hpp"
#include "shaker/run.hpp"

using namespace shaker;
using namespace shaker::test;

namespace {

struct Seen {
  std::vector<std::string> calls;
  std::vector<double> first_x;  // each frame's first position, as the sink got it
  std::thread::id made_on, written_on, destroyed_on;
  std::atomic<int> release{1 << 30};  // frames the sink may draw before it waits
};

class Recorder final : public FrameSink {
 public:
  explicit Recorder(Seen& seen) : seen_(seen) { seen_.made_on = std::this_thread::get_id(); }
  ~Recorder() override { seen_.destroyed_on = std::this_thread::get_id(); }
  void begin(const RunInfo& info) override { seen_.calls.push_back("begin " + info.scene_name); }
  void write(const Frame& f) override {
    while (static_cast<long>(seen_.first_x.size()) >= seen_.release.load()) std::this_thread::yield();
    seen_.written_on = std::this_thread::get_id();
    seen_.calls.push_back("frame " + std::to_string(f.index));
    seen_.first_x.push_back(f.position[0].x());
    if (f.index == 13) throw std::runtime_error("frame 13 cannot be written");
  }
  void end() override { seen_.calls.push_back("end"); }

 private:
  Seen& seen_;
};

Frame frame_of(long index, std::vector<Vec3>& position, std::vector<Vec3>& velocity) {
  return Frame{index, 0.1 * index, 0, EnergySample{}, position, velocity, {}};
}

}  // namespace

TEST_CASE("the picture thread draws copies of the frames in order, on its own thread", "[pictures]") {
  Seen seen;
  PictureThread pictures([&] { return std::make_unique<Recorder>(seen); });
  CHECK(seen.made_on != std::this_thread::get_id());
  RunInfo info;
  info.scene_name = "tiny";
  pictures.begin(info);
  std::vector<Vec3> position(5, Vec3(0, 0, 0)), velocity(5, Vec3(0, 0, 0));
  for (long k = 0; k < 5; ++k) {
    position[0] = Vec3(static_cast<double>(k), 0, 0);
    pictures.write(frame_of(k, position, velocity));
  }
  position[0] = Vec3(-1, 0, 0);  // the run's buffers change at once: the thread has its copy
  pictures.end();
  CHECK(seen.calls == std::vector<std::string>{"begin tiny", "frame 0", "frame 1", "frame 2", "frame 3", "frame 4", "end"});
  CHECK(seen.first_x == std::vector<double>{0, 1, 2, 3, 4});
  CHECK(seen.written_on == seen.made_on);
  CHECK(seen.destroyed_on == seen.made_on);
}

TEST_CASE("the picture thread's queue holds at most its bytes, and a failure comes back", "[pictures]") {
  Seen seen;
  seen.release = 0;  // the sink draws nothing until released
  const std::size_t per_frame = PictureThread::frame_bytes(5, false);
  PictureThread pictures([&] { return std::make_unique<Recorder>(seen); }, 3 * per_frame);
  pictures.begin(RunInfo{});
  std::vector<Vec3> position(5, Vec3(0, 0, 0)), velocity(5, Vec3(0, 0, 0));
  std::atomic<long> handed{0};
  std::thread engine([&] {
    try {
      for (long k = 0; k < 20; ++k) {
        pictures.write(frame_of(k, position, velocity));
        ++handed;
      }
    } catch (const std::runtime_error&) {
      handed = -handed;  // frame 13's failure, at a later write
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK(handed.load() == 3);  // one being drawn (held until drawn), two queued: the fourth waits for room
  seen.release = 1 << 30;
  engine.join();
  CHECK(handed.load() < -13);
  CHECK_NOTHROW(pictures.end());  // the failure was told once
  CHECK(seen.calls.back() == "end");  // the sink still ends
  CHECK(seen.calls[seen.calls.size() - 2] == "frame 13");  // and draws nothing after its failure
}

TEST_CASE("a picture sink that cannot be made fails where it is made", "[pictures]") {
  CHECK_THROWS_WITH(PictureThread([]() -> std::unique_ptr<FrameSink> { throw std::runtime_error("no GL here"); }),
                    "no GL here");
}

TEST_CASE("summary.json says where the wall time went", "[run]") {
  Scene s = scene_from(R"(
[system]
N = 60
rho = 0.3
eps = 0.9
[shaker]
lambda = 0.5
[schedule]
equilibration = 0
averaging_cycles = 3
samples_per_cycle = 10
)",
                       {});
  s.out_dir = fresh_dir("timing");
  const RunResult r = run_scene(s);
  std::ifstream in(s.out_dir / "summary.json");
  const auto t = nlohmann::json::parse(in)["timing"];
  double parts = 0;
  for (const char* k : {"event_loop_seconds", "cycle_table_and_means_seconds", "samples_and_outputs_seconds",
                        "histograms_and_profiles_seconds", "checkpoints_seconds", "picture_wait_seconds",
                        "energy_chart_seconds", "end_of_run_statistics_seconds", "other_seconds"}) {
    INFO(k);
    REQUIRE(t.contains(k));
    CHECK(t[k].get<double>() >= (std::string(k) == "other_seconds" ? -1e-3 : 0.0));
    parts += t[k].get<double>();
  }
  CHECK(t["event_loop_seconds"].get<double>() == r.engine_seconds);
  CHECK(parts == Approx(r.wall_seconds).margin(1e-6));  // the engine's thread's parts cover its wall time
  CHECK(t["rendering_seconds"] == 0.0);
  CHECK(t.at("writing_seconds").get<double>() > 0.0);  // timeseries.csv and run.h5, on the writer thread
}
