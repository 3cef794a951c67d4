#pragma once
// A scene: everything a run needs, read from TOML and validated key by key. Every key has a
// spec (type, default, range, meaning) in one table, which also drives --set and docs/scenes.md.
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "shaker/render_plugin.hpp"
#include "shaker/simulation.hpp"

namespace shaker {

// An error in a scene: names the file, the key and the reason.
class SceneError : public std::runtime_error {
 public:
  SceneError(const std::string& file, const std::string& key, const std::string& reason);
  std::string file, key, reason;
};

enum class Boundary { Walls, Periodic };
// "walls", "periodic", and back (an unknown name throws std::invalid_argument).
const char* name_of(Boundary boundary);
Boundary boundary_named(std::string_view name);
// Every name of a kind (ShakerLaw, WallRule, WallTiming, Boundary) in its table's order, for the
// key table.
template <class Kind>
std::vector<std::string> names_of();
// One species of a mixture, as a scene's [species.S] table gives it.
struct SpeciesScene {
  std::string name;               // A, B, C, ...: one capital letter, in order; A sets the units
  long n = 0;                     // species.S.N
  double sigma = 1.0;             // species.S.sigma, in sigma_A
  std::optional<double> m;        // species.S.m, in m_A; unset: sigma^3 (the same material density)
  std::optional<double> eps_w;    // species.S.eps_w; unset: system.eps_w
  std::optional<double> beta_w;   // species.S.beta_w; unset: system.beta_w
  double mass() const { return m ? *m : sigma * sigma * sigma; }
};

struct Scene {
  std::string name;
  std::filesystem::path source;   // the TOML file
  // Every key as set (file, sweep point and --set merged), "key=value" in TOML: with the file's
  // name, parse_scene("", source, settings) rebuilds this scene (checkpoints keep it).
  std::vector<std::string> settings;
  // The keys --set gave: an error about one of their values names --set, not the file.
  std::vector<std::string> set_keys;
  std::string origin(const std::string& key) const;  // "--set" or the file, for that key

  // [system]
  long n = 500;
  double rho = 0.5;
  Restitution restitution{0.9, -1.0, 1.0, -1.0, 0.4};
  Boundary x_boundary = Boundary::Walls;
  Boundary lateral = Boundary::Walls;  // y and z
  WallRule wall_rule = WallRule::Exact;
  WallTiming wall_timing = WallTiming::Exact;
  double cell_size = 0;               // 0: automatic
  double tc = 0;                      // TC model duration; 0: off
  // [species.A], [species.B], ...: a mixture. Empty (or one species, which then stands for
  // system.N): one species of sigma = m = 1. n counts every species' spheres; ids run through the
  // species in order (A's first).
  std::vector<SpeciesScene> species;
  std::map<std::string, double> pair_eps, pair_beta;  // system.eps_AB, ...: "AB" -> value as set
  std::optional<double> packing_fraction_key;  // system.packing_fraction, which then sets rho

  // [shaker]
  ShakerLaw law = ShakerLaw::Sawtooth;
  double lambda = 1.0;
  std::string lambda_unit = "sigma";  // sigma | box
  double phase = 0;

  // [initial]
  std::string placement = "lattice";  // lattice | random
  double initial_energy = 0;          // E* per sphere; 0: 3/2 v_w^2 (or 3/2 without shaker)
  std::vector<std::string> components{"x", "y", "z"};

  // [schedule]
  double equilibration_cycles = -1;   // < 0: automatic
  double averaging_cycles = 0;
  double collisions_per_sphere = 0;
  double min_averaging_cycles = 50;
  bool until_resolved = true;  // collisions_per_sphere runs average on until E*'s and Gamma's errors are resolved
  double target_error = 0;
  double max_cycles = 1e5;
  int samples_per_cycle = 20;
  unsigned long long seed = 1;
  double equilibration_window = 20;
  double equilibration_tolerance = 0.03;

  // [output]
  std::filesystem::path out_dir;      // default out/<name>
  bool timeseries = true;
  bool histograms = true;
  int histogram_bins = 81;
  bool h5md = true;
  double trajectory_every = 0;        // cycles; 0: final state only
  double checkpoint_every = 0;        // cycles; 0: only when interrupted
  bool profiles = false;
  int profile_bins = 32;

  // [render]
  double frames_every = 0;            // cycles; 0: no pictures
  double frames_until = 0;            // cycles; frames only up to this time (0: the whole run)
  RenderOptions render;

  // [debug]
  bool check_overlaps = false;

  // Derived.
  double box_side() const;            // L = (N / rho)^(1/3), rho = N sigma_A^3 / V (all species)
  double amplitude() const;           // lambda in sigma
  // (pi / 6) sum_s N_s sigma_s^3 / V (pi rho / 6 for one species).
  double packing_fraction() const;
  bool mixture() const { return species.size() > 1; }
  bool rough() const;                 // some beta or beta_w (a pair's or a species') above -1
  std::vector<double> diameters() const;  // one per sphere, by id
  // A mixture's species, pair restitutions (unset ones: system.eps, system.beta) and memberships;
  // empty for one species.
  Mixture species_mixture() const;
  SystemConfig system_config() const;
};

struct KeyDoc {
  std::string key, type, default_value, range, meaning;
};
const std::vector<KeyDoc>& scene_keys();

// A scene file expands to one or more points (a sweep when some keys hold lists).
struct SweepPoint {
  std::string label;                                  // e.g. run3, or rho=0.5
  std::vector<std::pair<std::string, std::string>> varied;  // key, value as written
  Scene scene;
};

// Reads and validates; `overrides` are key=value strings (TOML values), applied first.
std::vector<SweepPoint> load_scene(const std::filesystem::path& file,
                                   const std::vector<std::string>& overrides = {});
// A single-point scene; a sweep is an error here.
Scene load_single_scene(const std::filesystem::path& file,
                        const std::vector<std::string>& overrides = {});

// Every key of the scene as set, but output.dir, sorted: two runs with the same are the same run
// (summary.json keeps them; `shaker sweep --resume` compares them).
std::vector<std::string> run_settings(const Scene& scene);

// Parses TOML text (for tests); `file` is only used in messages.
std::vector<SweepPoint> parse_scene(const std::string& toml_text, const std::string& file,
                                    const std::vector<std::string>& overrides = {});

}  // namespace shaker
