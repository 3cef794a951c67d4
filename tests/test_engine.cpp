// The event loop's invariants: conservation, no overlaps, determinism, and the shaker's
// basic physics (elastic spheres heat up without bound).
#include <catch2/catch.hpp>

#include <cmath>

#include "helpers.hpp"

using namespace shaker;
using namespace shaker::test;

TEST_CASE("static elastic box: energy conserved to 1e-10 over 10^6 collisions", "[engine]") {
  auto sim = simulation_from(R"(
    [system]
    N = 1000
    rho = 0.5
    eps = 1.0
    [shaker]
    law = "none"
    [initial]
    energy = 1.5
  )");
  const double E0 = sim->energies().total();
  run_collisions(*sim, 1'000'000, 1.0);
  const double E1 = sim->energies().total();
  INFO("E0 = " << E0 << ", E1 = " << E1 << ", collisions " << sim->counts().collisions());
  CHECK(std::abs(E1 - E0) / E0 < 1e-10);
  CHECK(sim->min_pair_distance() >= 1.0 - 1e-9);
  CHECK(sim->counts().wall_x_low + sim->counts().wall_x_high > 0);
}

TEST_CASE("periodic elastic box: total momentum and energy conserved", "[engine]") {
  auto sim = simulation_from(R"(
    [system]
    N = 2000
    rho = 0.7
    eps = 1.0
    x_boundary = "periodic"
    lateral = "periodic"
    [shaker]
    law = "none"
    [initial]
    energy = 1.5
  )");
  const Vec3 P0 = sim->total_momentum();
  const double E0 = sim->energies().total();
  run_collisions(*sim, 500'000, 1.0);
  CHECK(P0.norm() < 1e-10);
  CHECK((sim->total_momentum() - P0).norm() < 1e-10 * std::sqrt(2000.0));
  CHECK(std::abs(sim->energies().total() - E0) / E0 < 1e-11);
  CHECK(sim->counts().wall_x_low + sim->counts().wall_lateral == 0);
  CHECK(sim->min_pair_distance() >= 1.0 - 1e-9);
}

TEST_CASE("dense inelastic shaker: no overlap and no escape at any event", "[engine]") {
  // debug.check_overlaps makes the engine verify every event and throw on a violation.
  for (const char* rho : {"0.9", "0.99"}) {
    auto sim = simulation_from(R"(
      [system]
      N = 500
      eps = 0.9
      [shaker]
      lambda = 1.0
      [debug]
      check_overlaps = true
    )", {std::string("system.rho=") + rho});
    REQUIRE_NOTHROW(run_collisions(*sim, 300'000, 0.5));
    CHECK(sim->min_pair_distance() >= 1.0 - 1e-9);
  }
}

TEST_CASE("large and tiny amplitudes and the sine shaker stay inside the box", "[engine]") {
  for (const char* sets : {"shaker.lambda=100", "shaker.lambda=0.001", "shaker.law=\"sine\""}) {
    INFO(sets);
    auto sim = simulation_from(R"(
      [system]
      N = 200
      rho = 0.3
      eps = 0.9
      [shaker]
      lambda = 1.0
      [debug]
      check_overlaps = true
    )", {sets, "shaker.lambda_unit=\"box\""});
    REQUIRE_NOTHROW(run_collisions(*sim, 100'000, 0.25));
  }
}

TEST_CASE("one slow sphere struck repeatedly by the walls never escapes", "[engine]") {
  for (const char* rule : {"exact", "paper"}) {
    auto sim = simulation_from(R"(
      [system]
      N = 1
      rho = 0.05
      eps = 0.9
      [shaker]
      lambda = 0.5
      [initial]
      energy = 0.01
      [debug]
      check_overlaps = true
    )", {std::string("system.wall_rule=\"") + rule + "\""});
    REQUIRE_NOTHROW(sim->run_until(2000.0));
    const auto& c = sim->counts();
    CHECK(c.oncoming > 100);
    CHECK(c.offgoing > 0);
    if (std::string(rule) == "paper") CHECK(c.paper_double > 0);
    else CHECK(c.paper_double == 0);
  }
}

TEST_CASE("elastic spheres in the shaker heat up without bound", "[engine]") {
  auto sim = simulation_from(R"(
    [system]
    N = 100
    rho = 0.5
    eps = 1.0
    [shaker]
    lambda = 1.0
    [initial]
    energy = 1.0
  )");
  // Energy averaged over successive blocks of 10 cycles must rise block after block.
  std::vector<double> blocks;
  for (int b = 0; b < 6; ++b) {
    double sum = 0;
    for (int k = 1; k <= 100; ++k) {
      sim->run_until(10.0 * b + 0.1 * k);
      sum += sim->energies().total();
    }
    blocks.push_back(sum / 100);
  }
  for (std::size_t b = 1; b < blocks.size(); ++b) {
    INFO("block " << b << ": " << blocks[b - 1] << " -> " << blocks[b]);
    CHECK(blocks[b] > blocks[b - 1]);
  }
  // Kinetic theory (the balance model with no loss): dE/dt grows as sqrt(E) once the spheres
  // outrun the walls, so E grows like t^2 and never levels off; over these 60 cycles that is
  // far more than a factor 3.
  CHECK(blocks.back() > 3 * blocks.front());
}

TEST_CASE("a seed gives the same run bit for bit", "[engine]") {
  const char* scene = R"(
    [system]
    N = 300
    rho = 0.6
    [schedule]
    seed = 42
  )";
  auto a = simulation_from(scene), b = simulation_from(scene);
  a->run_until(100.0);  // crosses the rebase at 64 cycles
  b->run_until(100.0);
  CHECK(a->counts().collisions() == b->counts().collisions());
  CHECK(a->energies().total() == b->energies().total());
  auto c = simulation_from(scene, {"schedule.seed=43"});
  c->run_until(100.0);
  CHECK(c->energies().total() != a->energies().total());
}

TEST_CASE("rough spheres with beta = -1 follow the smooth trajectory bit for bit", "[engine]") {
  // The same state through the smooth engine and through the rough one (spins stored and
  // updated, tangential restitution -1 at spheres and walls).
  const Scene s = scene_from(R"(
    [system]
    N = 300
    rho = 0.6
    eps = 0.8
  )");
  const auto state = make_initial_state(s);
  SystemConfig rough_cfg = s.system_config();
  REQUIRE_FALSE(rough_cfg.rough);
  rough_cfg.rough = true;
  auto smooth = make_simulation(s.system_config(), state);
  auto rough = make_simulation(rough_cfg, state);
  smooth->run_until(100.0);
  rough->run_until(100.0);
  std::vector<Vec3> v1, v2;
  smooth->velocities(v1);
  rough->velocities(v2);
  bool identical = true;
  for (std::size_t i = 0; i < v1.size(); ++i) identical = identical && (v1[i].array() == v2[i].array()).all();
  CHECK(identical);
  CHECK(smooth->counts().collisions() == rough->counts().collisions());
}

TEST_CASE("time is rebased without losing the wall phase over long runs", "[engine]") {
  auto sim = simulation_from(R"(
    [system]
    N = 50
    rho = 0.2
    eps = 0.9
    [shaker]
    lambda = 1.0
    [debug]
    check_overlaps = true
  )");
  sim->run_until(1000.25);
  CHECK(sim->time() == 1000.25);
  CHECK(sim->box().X(sim->time() - std::floor(sim->time())) == Approx(1.0));
  CHECK(sim->energies().box_x == Approx(1.0).margin(1e-12));
}

TEST_CASE("the shaker can be changed mid-run without the box jumping", "[engine]") {
  auto sim = simulation_from(R"(
    [system]
    N = 200
    rho = 0.4
    eps = 0.8
    [shaker]
    lambda = 1.0
    [debug]
    check_overlaps = true
  )");
  sim->run_until(20.1);  // on the falling branch of the saw-tooth: X = 1.6 - ... inside [-1, 1]
  const double X_before = sim->energies().box_x;
  sim->set_shaker(ShakerLaw::Sawtooth, 0.5);
  CHECK(sim->energies().box_x == Approx(X_before).margin(1e-12));
  REQUIRE_NOTHROW(sim->run_until(30.0));
  // Stopping the shaker: a freely cooling gas, whose energy only falls.
  sim->set_shaker(ShakerLaw::None, 0.0);
  double previous = sim->energies().total();
  for (int k = 1; k <= 10; ++k) {
    sim->run_until(30.0 + k);
    const double now = sim->energies().total();
    CHECK(now < previous);
    previous = now;
  }
  CHECK_THROWS_AS(simulation_from(R"(
    [system]
    N = 200
    rho = 0.4
    x_boundary = "periodic"
    [shaker]
    law = "none"
  )")->set_shaker(ShakerLaw::Sawtooth, 1.0), std::invalid_argument);
}

TEST_CASE("the TC model keeps a sticky dense gas from collapsing", "[engine]") {
  // eps = 0 at rho = 0.8: without tc, clusters form whose collisions pile up without end.
  auto sim = simulation_from(R"(
    [system]
    N = 500
    rho = 0.8
    eps = 0.0
    tc = 1e-4
    x_boundary = "periodic"
    lateral = "periodic"
    [shaker]
    law = "none"
  )");
  REQUIRE_NOTHROW(sim->run_until(5.0));
  CHECK(sim->counts().tc_elastic > 0);
  CHECK(sim->counts().tc_elastic < sim->counts().pair);
  CHECK(sim->min_pair_distance() >= 1.0 - 1e-9);
}
