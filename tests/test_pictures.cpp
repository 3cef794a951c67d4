// Pictures a user gets from a run: energy_fractions.png at the end of a run with frames,
// render.frames_until, the chart's panels, and run.h5 read back for `shaker render`.
// (`shaker render` and `shaker figure` end to end: tests/pictures/*.cmake.)
#include <catch2/catch.hpp>

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "helpers.hpp"
#include "shaker/box_motion.hpp"
#include "io/csv_table.hpp"
#include "io/h5md_reader.hpp"
#include "shaker/render_plugin.hpp"
#include "shaker/run.hpp"
#include "pictures/colour_range.hpp"
#include "pictures/run_plot.hpp"

using namespace shaker;
using namespace shaker::test;

namespace {

const char* kTiny = R"(
[system]
N = 60
rho = 0.3
eps = 0.9
[shaker]
lambda = 0.5
phase = 0.1
[schedule]
equilibration = 0
averaging_cycles = 2
samples_per_cycle = 10
[output]
histograms = false
)";


// Width and height from a PNG's IHDR chunk; {0, 0} when the file is not a PNG.
std::pair<int, int> png_size(const std::filesystem::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char head[24] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (!in || head[1] != 'P' || head[2] != 'N' || head[3] != 'G') return {0, 0};
  auto be32 = [&](int at) { return (head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) | head[at + 3]; };
  return {be32(16), be32(20)};
}

long count_frames(const std::filesystem::path& dir) {
  long n = 0;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

// The test binary is not beside the plugin: point the loader at it.
bool plugin_available() {
#ifdef SHAKER_RENDER_MODULE_PATH
  setenv("SHAKER_RENDER_MODULE", SHAKER_RENDER_MODULE_PATH, 0);
  unsetenv("DISPLAY");
  return true;
#else
  return false;
#endif
}

CsvTable synthetic_samples(double cycles, int per_cycle) {
  CsvTable t;
  t.names = {"time", "E", "E_xx", "E_yy", "E_zz"};
  t.columns.resize(5);
  for (int k = 0; k <= static_cast<int>(cycles * per_cycle); ++k) {
    const double time = static_cast<double>(k) / per_cycle;
    for (auto [c, v] : {std::pair{0, time}, std::pair{1, 6.0}, std::pair{2, 3.0}, std::pair{3, 2.0}, std::pair{4, 1.0}})
      t.columns[c].push_back(v);
  }
  return t;
}

}  // namespace

TEST_CASE("energy-fraction chart: one panel for a short run, samples and per-cycle means for a long one", "[pictures]") {
  const auto short_run = energy_fraction_panels(synthetic_samples(5, 10), "short");
  REQUIRE(short_run.size() == 1);
  REQUIRE(short_run[0].series.size() == 4);  // x, y, z and the 1/3 line
  CHECK(short_run[0].series[0].x.size() == 51);
  CHECK(short_run[0].series[0].y[7] == Approx(0.5));
  CHECK(short_run[0].series[3].y[0] == Approx(1.0 / 3.0));

  const auto long_run = energy_fraction_panels(synthetic_samples(30, 10), "long");
  REQUIRE(long_run.size() == 2);
  CHECK(long_run[0].series[0].x.back() == Approx(10.0));  // every sample of the first 10 cycles
  CHECK(long_run[0].series[0].x.size() == 101);
  CHECK(long_run[1].series[0].x.size() == 30);            // one point per whole cycle
  CHECK(long_run[1].series[1].y[12] == Approx(1.0 / 3.0));
}

TEST_CASE("a run with frames writes energy_fractions.png and frames only up to render.frames_until", "[pictures]") {
  if (!plugin_available()) {
    WARN("this build has no render plugin: nothing to test");
    return;
  }
  Scene s = scene_from(kTiny, {"render.frames_every=0.5", "render.frames_until=1", "render.width=160",
                               "render.height=120", "output.h5md=false"});
  s.out_dir = fresh_dir("fractions");
  const RunResult r = run_scene(s);
  REQUIRE(r.status == RunStatus::Ok);
  CHECK(count_frames(s.out_dir / "frames") == 3);  // t = 0, 0.5, 1; none after frames_until
  CHECK(png_size(s.out_dir / "frames" / "frame_00002.png") == std::pair{160, 120});
  const auto png = s.out_dir / "energy_fractions.png";
  REQUIRE(std::filesystem::exists(png));
  CHECK(png_size(png).first == 1200);
  std::ifstream in(s.out_dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  CHECK(summary["pictures"]["energy_fractions"] == "energy_fractions.png");
  CHECK(summary["status"] == "ok");  // the annotation keeps the run's own fields
  CHECK(summary["means"].contains("E"));
}

TEST_CASE("a chart that cannot be drawn is noted in summary.json and the run stands", "[pictures]") {
  if (!plugin_available()) {
    WARN("this build has no render plugin: nothing to test");
    return;
  }
  Scene s = scene_from(kTiny, {"render.frames_every=1", "render.width=64", "render.height=64", "output.h5md=false",
                               "output.timeseries=false"});
  s.out_dir = fresh_dir("fractions-failed");
  const RunResult r = run_scene(s);
  CHECK(r.status == RunStatus::Ok);
  std::ifstream in(s.out_dir / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  // Without timeseries.csv the chart comes from the per-cycle means; with fewer than two of them
  // (a run stopped in its second cycle), the summary says why there is none.
  CHECK(summary["pictures"]["energy_fractions"] == "energy_fractions.png");
  s.out_dir = fresh_dir("fractions-none");
  RunHooks hooks;
  hooks.stop_after_cycles = 1.5;
  const RunResult stopped = run_scene(s, hooks);
  CHECK(stopped.status == RunStatus::Interrupted);
  std::ifstream again(s.out_dir / "summary.json");
  const auto annotated = nlohmann::json::parse(again);
  CHECK(annotated["pictures"]["energy_fractions"].is_null());
  CHECK_THAT(annotated["pictures"]["energy_fractions_error"].get<std::string>(), Catch::Contains("fewer than two"));
  CHECK(annotated["status"] == "interrupted");
  CHECK_FALSE(std::filesystem::exists(s.out_dir / "energy_fractions.png"));
}

TEST_CASE("run.h5 read back: the parameters render needs and the stored frames", "[pictures]") {
  Scene s = scene_from(kTiny, {"output.trajectory_every=0.25"});
  s.out_dir = fresh_dir("h5-read");
  run_scene(s);
  const H5mdReader reader(s.out_dir / "run.h5");
  const StoredRunInfo& run = reader.run();
  CHECK(run.info.n == 60);
  CHECK(run.info.box_side == Approx(s.box_side()));
  CHECK(run.info.lambda == 0.5);
  CHECK(run.law == ShakerLaw::Sawtooth);
  CHECK(run.phase == 0.1);
  CHECK_FALSE(run.info.rough);
  // One species: sigma = m = 1 for every sphere.
  REQUIRE(run.info.masses.size() == 60);
  CHECK(std::all_of(run.info.masses.begin(), run.info.masses.end(), [](float m) { return m == 1.0f; }));
  CHECK(std::all_of(run.info.radii.begin(), run.info.radii.end(), [](float a) { return a == 0.5f; }));
  // 0, 0.25, ..., 2: the final state at t = 2 is that frame, not stored again.
  REQUIRE(run.frame_times.size() == 9);
  CHECK(run.frame_times[4] == 1.0);
  // The box's motion as stored, X(t) = lambda tri(t + phase), at every frame.
  const BoxMotion box(ShakerLaw::Sawtooth, 0.5, 0.1);
  REQUIRE(run.frame_box_x.size() == 9);
  for (std::size_t k = 0; k < 9; ++k) {
    CHECK(run.frame_box_x[k] == Approx(box.X(run.frame_times[k])).margin(1e-12));
    CHECK(run.frame_box_v[k] == box.V(run.frame_times[k]));
  }
  std::vector<Vec3> position, velocity, spin;
  reader.read_frame(8, position, velocity, spin);
  REQUIRE(position.size() == 60);
  CHECK(spin.empty());
  bool inside = true;  // stored positions are box-frame
  for (const Vec3& p : position) inside = inside && p.minCoeff() >= 0.5 - 1e-9 && p.maxCoeff() <= s.box_side() - 0.5 + 1e-9;
  CHECK(inside);
  CHECK_THROWS_WITH(reader.read_frame(9, position, velocity, spin), Catch::Contains("does not exist"));
}

TEST_CASE("run.h5 stores each sphere's mass and diameter, and render reads them back", "[pictures]") {
  // Two species: the file tells them apart without the scene (shaker render draws them so).
  Scene mix = scene_from(R"(
[system]
packing_fraction = 0.2
eps = 0.9
[species.A]
N = 30
[species.B]
N = 20
sigma = 1.5
m = 3
[shaker]
lambda = 0.5
[initial]
placement = "random"
[schedule]
equilibration = 0
averaging_cycles = 1
samples_per_cycle = 4
[output]
histograms = false
trajectory_every = 1
)");
  mix.out_dir = fresh_dir("h5-two-species");
  run_scene(mix);
  const H5mdReader mix_reader(mix.out_dir / "run.h5");
  const StoredRunInfo& stored = mix_reader.run();
  REQUIRE(stored.info.masses.size() == 50);
  REQUIRE(stored.info.radii.size() == 50);
  CHECK(std::count(stored.info.masses.begin(), stored.info.masses.end(), 3.0f) == 20);
  CHECK(std::count(stored.info.radii.begin(), stored.info.radii.end(), 0.75f) == 20);
  for (std::size_t i = 0; i < 50; ++i) CHECK((stored.info.masses[i] == 3.0f) == (stored.info.radii[i] == 0.75f));
  // The energies render prints and plots from a stored frame weigh the masses as the run did:
  // at t = 1, a sample and a frame both, they are timeseries.csv's (printed to 10 digits).
  std::vector<Vec3> position, velocity, spin;
  const std::size_t last = stored.frame_times.size() - 1;
  REQUIRE(stored.frame_times[last] == 1.0);
  mix_reader.read_frame(last, position, velocity, spin);
  const EnergySample e = stored_frame_energies(stored, last, velocity, spin);
  const CsvTable series = read_csv(mix.out_dir / "timeseries.csv");
  const std::size_t row = series.rows() - 1;
  REQUIRE(series.column("time")[row] == 1.0);
  CHECK(e.total() == Approx(series.column("E")[row]).epsilon(1e-9));
  CHECK(e.lab.x() == Approx(series.column("E_xx")[row]).epsilon(1e-9));
  CHECK(e.com.x() == Approx(series.column("E_com_xx")[row]).epsilon(1e-9));
}

// Every value of a one-dimensional dataset of run.h5, as doubles.
std::vector<double> h5_column(const H5::H5File& file, const std::string& path) {
  H5::DataSet set = file.openDataSet(path);
  std::vector<double> values(static_cast<std::size_t>(set.getSpace().getSimpleExtentNpoints()));
  set.read(values.data(), H5::PredType::NATIVE_DOUBLE);
  return values;
}

TEST_CASE("run.h5: one step grid for every element, times increasing, the box at every frame", "[pictures]") {
  // Frames every 0.3 cycles and 10 samples a cycle: frames fall between samples, so the step
  // grid must be finer than the samples' (0.3 = 3 samples: 10 steps a cycle suffice; 0.25
  // needs 20).
  for (const auto& [every, steps] : {std::pair{0.3, 10L}, std::pair{0.25, 20L}}) {
    Scene s = scene_from(kTiny, {"output.trajectory_every=" + std::to_string(every)});
    s.out_dir = fresh_dir("h5-steps");
    run_scene(s);
    H5::H5File file((s.out_dir / "run.h5").string(), H5F_ACC_RDONLY);
    long steps_per_cycle = 0;
    file.openGroup("parameters").openAttribute("steps_per_cycle").read(H5::PredType::NATIVE_LONG, &steps_per_cycle);
    CHECK(steps_per_cycle == steps);
    for (const char* element : {"particles/all/position", "particles/all/velocity", "particles/all/box/edges",
                                "particles/all/box/displacement", "observables/kinetic_energy_lab", "observables/box_x"}) {
      INFO(element << " every " << every);
      const auto time = h5_column(file, std::string(element) + "/time");
      const auto step = h5_column(file, std::string(element) + "/step");
      REQUIRE(time.size() == step.size());
      for (std::size_t k = 0; k < time.size(); ++k) {
        CHECK(step[k] == std::round(time[k] * static_cast<double>(steps)));
        CHECK(std::abs(step[k] - time[k] * static_cast<double>(steps)) < 1e-6);  // on the grid
        if (k > 0) CHECK(time[k] > time[k - 1]);
      }
    }
    // The box element has one row per particle frame, and its value is the cube L.
    H5::DataSet edges = file.openDataSet("particles/all/box/edges/value");
    hsize_t dims[3] = {0, 0, 0};
    edges.getSpace().getSimpleExtentDims(dims);
    CHECK(dims[0] == h5_column(file, "particles/all/position/time").size());
    CHECK(dims[1] == 3);
    CHECK(dims[2] == 3);
  }
}

TEST_CASE("the automatic colour range is the 99th percentile rounded up to a round number", "[pictures]") {
  auto top = [](std::vector<float> energies) { return energy_range_top(energies); };
  std::vector<float> ramp(1000);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<float>(i) * 0.1f;  // 0 ... 99.9
  CHECK(top(ramp) == Approx(100.0));  // the 99th percentile is 99.0
  for (float& e : ramp) e *= 1.3f;    // 128.7: the next round number is 150
  CHECK(top(ramp) == Approx(150.0));
  CHECK(top({0.0f, 0.0f}) == 1.0);  // nothing moves: a range that still maps every value
  CHECK(top({}) == 1.0);
  CHECK(top({0.0031f}) == Approx(0.004));
}

TEST_CASE("a mixture's first-frame colour range weighs each sphere's mass, as its colours do", "[pictures]") {
  // 100 spheres at unit speed: energy 1/2 each, or 2 for the 4-times heavier half; the 99th
  // percentile is then the heavy spheres' 2. The box frame removes its velocity along x.
  const std::vector<Vec3> v(100, Vec3(0, 1, 0));
  std::vector<float> masses(100, 1.0f);
  for (std::size_t i = 50; i < 100; ++i) masses[i] = 4.0f;
  CHECK(first_frame_colour_top(v, 0.0, {}) == Approx(0.5));
  CHECK(first_frame_colour_top(v, 0.0, masses) == Approx(2.0));
  CHECK(first_frame_colour_top(std::vector<Vec3>(100, Vec3(3, 0, 0)), 3.0, masses) == 1.0);  // at rest in the box
}

TEST_CASE("run.h5 that is missing or not HDF5 gives a message, not a crash", "[pictures]") {
  const auto dir = fresh_dir("h5-bad");
  std::filesystem::create_directories(dir);
  CHECK_THROWS_WITH(H5mdReader(dir / "run.h5"), Catch::Contains("does not exist"));
  std::ofstream(dir / "run.h5") << "not an HDF5 file\n";
  CHECK_THROWS_WITH(H5mdReader(dir / "run.h5"), Catch::Contains("not a readable HDF5 file"));
}
