#pragma once
// Builds systems for tests straight from scene keys, as a user's scene would.
#include <memory>
#include <string>
#include <vector>

#include "shaker/initial_state.hpp"
#include "shaker/scene.hpp"

namespace shaker::test {

inline Scene scene_from(const std::string& toml, const std::vector<std::string>& sets = {}) {
  return parse_scene(toml, "test.toml", sets).front().scene;
}

inline std::unique_ptr<Simulation> simulation_from(const std::string& toml, const std::vector<std::string>& sets = {}) {
  const Scene s = scene_from(toml, sets);
  return make_simulation(s.system_config(), make_initial_state(s));
}

// Advances in steps of dt until at least `collisions` collisions have happened.
inline void run_collisions(Simulation& sim, std::uint64_t collisions, double dt) {
  const std::uint64_t target = sim.counts().collisions() + collisions;
  while (sim.counts().collisions() < target) sim.run_until(sim.time() + dt);
}

}  // namespace shaker::test
