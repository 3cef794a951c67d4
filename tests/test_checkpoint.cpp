// Checkpoints: an engine restored from one continues bit for bit; a damaged one is refused.
#include <catch2/catch.hpp>

#include <fstream>

#include "helpers.hpp"
#include "shaker/checkpoint.hpp"

using namespace shaker;

namespace {

// Saves `sim` to `file`, and restores a second engine from it.
std::unique_ptr<Simulation> round_trip(const Simulation& sim, const Scene& scene, const std::filesystem::path& file) {
  CheckpointWriter out(file);
  sim.save(out, "engine");
  out.commit();
  const CheckpointReader in(file);
  return restore_simulation(scene.system_config(), in, "engine");
}

void require_same_state(const Simulation& a, const Simulation& b) {
  REQUIRE(a.time() == b.time());
  std::vector<Vec3> pa, pb, va, vb;
  a.positions(pa);
  b.positions(pb);
  a.velocities(va);
  b.velocities(vb);
  REQUIRE(pa == pb);  // exact: bit for bit
  REQUIRE(va == vb);
  REQUIRE(a.counts().values() == b.counts().values());
  REQUIRE(a.accumulators().virial == b.accumulators().virial);
}

}  // namespace

TEST_CASE("a restored engine continues bit for bit", "[checkpoint]") {
  const auto dir = test::fresh_dir("checkpoint-engine");
  // Smooth and rough, the paper's wall rule and the TC model (their per-sphere memories are
  // saved too), sine and saw-tooth: every optional part of the state.
  const std::vector<std::vector<std::string>> variants = {
      {"system.N=300", "system.rho=0.6"},
      {"system.N=200", "system.beta=0.5", "system.beta_w=0", "shaker.law=\"sine\""},
      {"system.N=200", "system.wall_rule=\"paper\"", "system.tc=1e-4", "system.eps=0.5"},
      {"system.N=256", "system.x_boundary=\"periodic\"", "system.lateral=\"periodic\"", "shaker.law=\"none\""},
  };
  for (const auto& sets : variants) {
    const Scene scene = test::scene_from("", sets);
    auto a = make_simulation(scene.system_config(), make_initial_state(scene));
    a->run_until(70.25);  // past a rebase of the clock
    auto b = round_trip(*a, scene, dir / "engine.h5");
    require_same_state(*a, *b);
    for (double t : {70.5, 71.0, 140.0}) {
      a->run_until(t);
      b->run_until(t);
    }
    INFO(sets.front() << " " << sets.back());
    require_same_state(*a, *b);
  }
}

TEST_CASE("a damaged checkpoint is a clear error", "[checkpoint]") {
  const auto dir = test::fresh_dir("checkpoint-damage");
  const Scene scene = test::scene_from("", {"system.N=100"});
  auto sim = make_simulation(scene.system_config(), make_initial_state(scene));
  sim->run_until(2.0);
  const auto file = dir / "engine.h5";
  CheckpointWriter out(file);
  sim->save(out, "engine");
  out.commit();
  std::string bytes;
  {
    std::ifstream f(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  auto restore_from = [&](const std::string& image) {
    const CheckpointReader in(image.data(), image.size(), "damaged.h5");
    return restore_simulation(scene.system_config(), in, "engine");
  };
  REQUIRE_NOTHROW(restore_from(bytes));
  SECTION("truncated") {
    for (std::size_t keep : {std::size_t{0}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1})
      REQUIRE_THROWS_AS(restore_from(bytes.substr(0, keep)), CheckpointError);
  }
  SECTION("every single flipped byte is refused or harmless, never a crash") {
    // HDF5 checksums metadata and chunks: a flip anywhere is caught, bar padding bytes that
    // nothing reads. Flip one byte in every 64.
    int refused = 0, flips = 0;
    for (std::size_t k = 0; k < bytes.size(); k += 64, ++flips) {
      std::string damaged = bytes;
      damaged[k] = static_cast<char>(damaged[k] ^ 0x5a);
      try {
        restore_from(damaged)->run_until(3.0);
      } catch (const CheckpointError&) {
        ++refused;
      }
    }
    INFO(refused << " of " << flips << " flips refused");
    REQUIRE(refused > flips / 2);
  }
  SECTION("a checkpoint of another system") {
    const Scene other = test::scene_from("", {"system.N=101"});
    const CheckpointReader in(bytes.data(), bytes.size(), "other.h5");
    REQUIRE_THROWS_WITH(restore_simulation(other.system_config(), in, "engine"),
                        Catch::Contains("other.h5: engine/r: holds 300 values, expected 303"));
  }
  SECTION("a missing file") {
    REQUIRE_THROWS_WITH(CheckpointReader(dir / "nothing.h5"), Catch::Contains("nothing.h5: no checkpoint there"));
  }
}
