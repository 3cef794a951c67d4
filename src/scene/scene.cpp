#include "shaker/scene.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "scene/closest_name.hpp"

namespace shaker {

SceneError::SceneError(const std::string& file_, const std::string& key_, const std::string& reason_)
    : std::runtime_error(fmt::format("{}: {}{}", file_, key_.empty() ? "" : key_ + ": ", reason_)),
      file(file_), key(key_), reason(reason_) {}

double Scene::box_side() const { return std::cbrt(static_cast<double>(n) / rho); }
double Scene::amplitude() const { return lambda_unit == "box" ? lambda * box_side() : lambda; }

std::string Scene::origin(const std::string& key) const {
  return std::find(set_keys.begin(), set_keys.end(), key) != set_keys.end() ? "--set" : source.string();
}

double Scene::packing_fraction() const {
  if (species.empty()) return M_PI * rho / 6;
  double volume = 0;  // sum N_s sigma_s^3
  for (const SpeciesScene& k : species) volume += static_cast<double>(k.n) * k.sigma * k.sigma * k.sigma;
  return M_PI / 6 * volume / std::pow(box_side(), 3);
}

bool Scene::rough() const {
  bool any = restitution.beta != -1.0 || restitution.beta_w != -1.0;
  for (const auto& [pair, beta] : pair_beta) any = any || beta != -1.0;
  for (const SpeciesScene& k : species) any = any || k.beta_w.value_or(-1.0) != -1.0;
  return any;
}

std::vector<double> Scene::diameters() const {
  if (species.empty()) return std::vector<double>(static_cast<std::size_t>(n), 1.0);
  std::vector<double> sigma;
  for (const SpeciesScene& k : species) sigma.insert(sigma.end(), static_cast<std::size_t>(k.n), k.sigma);
  return sigma;
}

Mixture Scene::species_mixture() const {
  Mixture m;
  if (!mixture()) return m;
  const std::size_t count = species.size();
  for (std::size_t s = 0; s < count; ++s) {
    const SpeciesScene& k = species[s];
    m.species.push_back({k.name, k.sigma, k.mass(), k.eps_w.value_or(restitution.eps_w), k.beta_w.value_or(restitution.beta_w)});
    m.of.insert(m.of.end(), static_cast<std::size_t>(k.n), static_cast<std::uint8_t>(s));
  }
  m.eps.assign(count * count, restitution.eps);
  m.beta.assign(count * count, restitution.beta);
  auto put = [&](const std::map<std::string, double>& given, std::vector<double>& table) {
    for (const auto& [pair, value] : given) {
      const std::size_t i = static_cast<std::size_t>(pair[0] - 'A'), j = static_cast<std::size_t>(pair[1] - 'A');
      table[i * count + j] = table[j * count + i] = value;
    }
  };
  put(pair_eps, m.eps);
  put(pair_beta, m.beta);
  return m;
}

SystemConfig Scene::system_config() const {
  SystemConfig c;
  c.n = n;
  c.box_side = box_side();
  c.restitution = restitution;
  c.mixture = species_mixture();
  c.rough = rough();
  c.periodic_x = x_boundary == Boundary::Periodic;
  c.periodic_yz = lateral == Boundary::Periodic;
  c.law = law;
  c.lambda = amplitude();
  c.phase = phase;
  c.wall_rule = wall_rule;
  c.wall_timing = wall_timing;
  c.cell_size = cell_size;
  c.tc = tc;
  c.check_overlaps = check_overlaps;
  return c;
}

namespace {

using Setter = std::function<void(Scene&, const toml::node&)>;
// Keys that name species: <S> in the documented name stands for one (species.<S>.N), <ST> for a
// pair (system.eps_<ST>); the setter gets the names ("B", "AB").
using NamedSetter = std::function<void(Scene&, const std::string& names, const toml::node&)>;
struct Key {
  KeyDoc doc;
  Setter set;
  bool is_list = false;  // its value is a list (so a list is not a sweep)
  NamedSetter set_named = nullptr;
};

struct Reject {
  std::string reason;
};

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "a list";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

double as_real(const toml::node& node) {
  if (auto v = node.value_exact<double>()) return *v;
  if (auto v = node.value_exact<int64_t>()) return static_cast<double>(*v);
  throw Reject{"expected a number, got " + type_name(node)};
}

double checked_real(const toml::node& node, double lo, double hi, bool open_lo) {
  const double x = as_real(node);
  if (std::isnan(x)) throw Reject{"is NaN"};
  if (std::isinf(x)) throw Reject{"is infinite"};
  if (x < lo || x > hi || (open_lo && x == lo))
    throw Reject{fmt::format("{} is outside {}{}, {}]", x, open_lo ? "(" : "[", lo, hi)};
  return x;
}

Key real(std::string key, double Scene::*field, std::string def, double lo, double hi, bool open_lo,
         std::string meaning) {
  std::string range = fmt::format("{}{}, {}]", open_lo ? "(" : "[", lo, hi);
  return {{key, "number", def, range, meaning},
          [=](Scene& s, const toml::node& v) { s.*field = checked_real(v, lo, hi, open_lo); }};
}

int64_t checked_integer(const toml::node& v, long long lo, long long hi) {
  auto x = v.value_exact<int64_t>();
  if (!x) {
    // Accept 1e6-style numbers that are whole.
    auto d = v.value_exact<double>();
    if (!d || std::floor(*d) != *d || std::isinf(*d))
      throw Reject{"expected an integer, got " + type_name(v)};
    // Range first: casting a double beyond int64 is undefined (found by the fuzzer).
    // 0x1p63 itself rounds equal to double(INT64_MAX) yet does not fit.
    if (*d < static_cast<double>(lo) || *d > static_cast<double>(hi) || *d >= 0x1p63)
      throw Reject{fmt::format("{} is outside [{}, {}]", *d, lo, hi)};
    x = static_cast<int64_t>(*d);
  }
  if (*x < lo || *x > hi) throw Reject{fmt::format("{} is outside [{}, {}]", *x, lo, hi)};
  return *x;
}

template <class Int>
Key integer(std::string key, Int Scene::*field, std::string def, long long lo, long long hi,
            std::string meaning) {
  return {{key, "integer", def, fmt::format("[{}, {}]", lo, hi), meaning},
          [=](Scene& s, const toml::node& v) { s.*field = static_cast<Int>(checked_integer(v, lo, hi)); }};
}

// The scene's entry for species `name`, made (in name order) when the scene first mentions it.
SpeciesScene& species_named(Scene& s, const std::string& name) {
  auto at = std::find_if(s.species.begin(), s.species.end(), [&](const SpeciesScene& k) { return k.name >= name; });
  if (at == s.species.end() || at->name != name) {
    SpeciesScene k;
    k.name = name;
    at = s.species.insert(at, k);
  }
  return *at;
}

// A key of [species.<S>]: `apply` gets the species and the value.
Key species_key(std::string leaf, std::string type, std::string def, std::string range, std::string meaning,
                std::function<void(SpeciesScene&, const toml::node&)> apply) {
  return {{"species.<S>." + leaf, type, def, range, meaning},
          nullptr,
          false,
          [=](Scene& s, const std::string& name, const toml::node& v) { apply(species_named(s, name), v); }};
}

// A pair's restitution, system.eps_<ST> or system.beta_<ST>, into `table`.
Key pair_key(std::string stem, std::map<std::string, double> Scene::*table, double lo, double hi, std::string def,
             std::string meaning) {
  return {{"system." + stem + "_<ST>", "number", def, fmt::format("[{}, {}]", lo, hi), meaning},
          nullptr,
          false,
          [=](Scene& s, const std::string& pair, const toml::node& v) {
            if (pair[0] > pair[1])
              throw Reject{fmt::format("a pair is named in alphabetical order: write system.{}_{}{}", stem, pair[1], pair[0])};
            (s.*table)[pair] = checked_real(v, lo, hi, false);
          }};
}

Key boolean(std::string key, bool Scene::*field, std::string def, std::string meaning) {
  return {{key, "boolean", def, "true, false", meaning}, [=](Scene& s, const toml::node& v) {
            auto x = v.value_exact<bool>();
            if (!x) throw Reject{"expected true or false, got " + type_name(v)};
            s.*field = *x;
          }};
}

std::string choice_of(const toml::node& v, const std::vector<std::string>& allowed) {
  auto x = v.value_exact<std::string>();
  if (!x) throw Reject{"expected a string, got " + type_name(v)};
  for (const auto& a : allowed)
    if (*x == a) return *x;
  throw Reject{fmt::format("'{}' is not one of: {}", *x, fmt::join(allowed, ", "))};
}

Key choice(std::string key, std::function<void(Scene&, const std::string&)> apply, std::string def,
           std::vector<std::string> allowed, std::string meaning) {
  return {{key, "string", def, fmt::format("{}", fmt::join(allowed, ", ")), meaning},
          [=](Scene& s, const toml::node& v) { apply(s, choice_of(v, allowed)); }};
}

// Cycles, or the word "auto" where allowed.
Key cycles_or_auto(std::string key, double Scene::*field, std::string meaning) {
  return {{key, "number or \"auto\"", "\"auto\"", "[0, 1e9] or auto", meaning},
          [=](Scene& s, const toml::node& v) {
            if (auto text = v.value_exact<std::string>()) {
              if (*text != "auto") throw Reject{fmt::format("'{}' is neither a number nor \"auto\"", *text)};
              s.*field = -1;
              return;
            }
            s.*field = checked_real(v, 0, 1e9, false);
          }};
}

const std::vector<Key>& keys() {
  static const std::vector<Key> table = [] {
    std::vector<Key> k;
    k.push_back({{"name", "string", "file name", "any", "label of the run in tables and output folders"},
                 [](Scene& s, const toml::node& v) {
                   auto x = v.value_exact<std::string>();
                   if (!x || x->empty()) throw Reject{"expected a non-empty string"};
                   s.name = *x;
                 }});
    k.push_back(integer("system.N", &Scene::n, "500", 1, 100'000'000, "number of spheres"));
    k.push_back(real("system.rho", &Scene::rho, "0.5", 0, 1.4, true,
                     "number density N sigma^3 / V (packing fraction pi rho / 6); initial.placement = \"random\" "
                     "reaches 1.146 (packing fraction 0.60) in a large periodic box, less with walls (1.02 for N = 500 "
                     "in walls), the lattice up to 1.4 where its planes fit N (1.25 for N = 500 in walls); a state out "
                     "of reach is an error giving the densest each placement reaches for its N; with [species] tables "
                     "the total number density in sigma_A units"));
    k.push_back({{"system.packing_fraction", "number", "unset", "(0, 0.7405]",
                  "sets the box by the packing fraction (pi / 6) sum_s N_s sigma_s^3 / V instead of system.rho "
                  "(not both); the natural measure for a mixture, whose spheres' sizes differ"},
                 [](Scene& s, const toml::node& v) { s.packing_fraction_key = checked_real(v, 0, 0.7405, true); }});
    k.push_back({{"system.eps", "number", "0.9", "[0, 1]", "sphere-sphere normal restitution"},
                 [](Scene& s, const toml::node& v) { s.restitution.eps = checked_real(v, 0, 1, false); }});
    k.push_back({{"system.eps_w", "number", "1", "[0, 1]", "sphere-wall normal restitution"},
                 [](Scene& s, const toml::node& v) { s.restitution.eps_w = checked_real(v, 0, 1, false); }});
    k.push_back({{"system.beta", "number", "-1", "[-1, 1]",
                  "sphere-sphere tangential restitution: -1 smooth, +1 perfectly rough"},
                 [](Scene& s, const toml::node& v) { s.restitution.beta = checked_real(v, -1, 1, false); }});
    k.push_back({{"system.beta_w", "number", "-1", "[-1, 1]", "sphere-wall tangential restitution"},
                 [](Scene& s, const toml::node& v) { s.restitution.beta_w = checked_real(v, -1, 1, false); }});
    k.push_back({{"system.q", "number", "0.4", "(0, 1]", "moment of inertia factor, I = q m a^2"},
                 [](Scene& s, const toml::node& v) { s.restitution.q = checked_real(v, 0, 1, true); }});
    k.push_back(pair_key("eps", &Scene::pair_eps, 0, 1, "system.eps",
                         "normal restitution between species S and T of a mixture (S, T in alphabetical order: "
                         "eps_AA, eps_AB, eps_BB)"));
    k.push_back(pair_key("beta", &Scene::pair_beta, -1, 1, "system.beta",
                         "tangential restitution between species S and T of a mixture (beta_AB, ...)"));
    k.push_back(choice("system.x_boundary", [](Scene& s, const std::string& x) { s.x_boundary = boundary_named(x); },
                       "\"walls\"", names_of<Boundary>(),
                       "x boundaries: the shaker's moving walls, or periodic (needs shaker.law = \"none\")"));
    k.push_back(choice("system.lateral", [](Scene& s, const std::string& x) { s.lateral = boundary_named(x); },
                       "\"walls\"", names_of<Boundary>(),
                       "y and z boundaries: rigid walls moving with the box in x, or periodic"));
    k.push_back(choice("system.wall_rule",
                       [](Scene& s, const std::string& x) { s.wall_rule = wall_rule_named(x); },
                       "\"exact\"", names_of<WallRule>(),
                       "x-wall impacts: exact reflection in the wall frame, or the paper's rule (3c) for double collisions"));
    k.push_back(choice("system.wall_timing",
                       [](Scene& s, const std::string& x) { s.wall_timing = wall_timing_named(x); },
                       "\"exact\"", names_of<WallTiming>(),
                       "x-wall contact times: exact, or the paper's band procedure (its eqs (1)-(2) with t_C = 0, a model "
                       "variant): a sphere still chasing an off-going wall when the wall turns is struck at that instant, "
                       "wherever it is in the band the wall sweeps (saw-tooth only)"));
    k.push_back(real("system.tc", &Scene::tc, "0 (off)", 0, 1e6, false,
                     "TC model (Luding and McNamara 1998): a sphere-sphere collision within tc cycles of "
                     "either sphere's previous one is elastic, which prevents inelastic collapse"));
    k.push_back(real("system.cell_size", &Scene::cell_size, "0 (automatic)", 0, 1e6, false,
                     "minimum cell side in sigma (>= 1 when set); 0 chooses from the density"));
    k.push_back(species_key("N", "integer", "required", "[1, 100000000]",
                            "spheres of species S (S = A, B, C, ...: one capital letter, in order from A); a scene "
                            "with [species] tables is a mixture and has no system.N",
                            [](SpeciesScene& k, const toml::node& v) { k.n = static_cast<long>(checked_integer(v, 1, 100'000'000)); }));
    k.push_back(species_key("sigma", "number", "1", "(0, 1000]",
                            "diameter of species S in sigma_A (species A sets the unit: sigma_A = 1)",
                            [](SpeciesScene& k, const toml::node& v) { k.sigma = checked_real(v, 0, 1000, true); }));
    k.push_back(species_key("m", "number", "sigma^3", "(0, 1e12]",
                            "mass of species S in m_A (species A sets the unit: m_A = 1); by default the same "
                            "material density as A",
                            [](SpeciesScene& k, const toml::node& v) { k.m = checked_real(v, 0, 1e12, true); }));
    k.push_back(species_key("eps_w", "number", "system.eps_w", "[0, 1]", "sphere-wall normal restitution of species S",
                            [](SpeciesScene& k, const toml::node& v) { k.eps_w = checked_real(v, 0, 1, false); }));
    k.push_back(species_key("beta_w", "number", "system.beta_w", "[-1, 1]",
                            "sphere-wall tangential restitution of species S",
                            [](SpeciesScene& k, const toml::node& v) { k.beta_w = checked_real(v, -1, 1, false); }));
    k.push_back(choice("shaker.law",
                       [](Scene& s, const std::string& x) { s.law = shaker_law_named(x); },
                       "\"sawtooth\"", names_of<ShakerLaw>(),
                       "box displacement X(t): triangle wave of amplitude lambda, sine, or a box at rest"));
    k.push_back(real("shaker.lambda", &Scene::lambda, "1", 0, 1e6, false, "shaker amplitude (see shaker.lambda_unit)"));
    k.push_back(choice("shaker.lambda_unit", [](Scene& s, const std::string& x) { s.lambda_unit = x; },
                       "\"sigma\"", {"sigma", "box"}, "unit of shaker.lambda: sphere diameters or box sides L"));
    k.push_back(real("shaker.phase", &Scene::phase, "0", 0, 1, false, "initial phase of the shaker, in cycles"));
    k.push_back(choice("initial.placement", [](Scene& s, const std::string& x) { s.placement = x; },
                       "\"lattice\"", {"lattice", "random"},
                       "initial positions: random sites of an FCC lattice (stretched per axis, face- or body-centred, "
                       "where that fits N better), or random: random sequential addition, compressed beyond packing "
                       "fraction 0.30 by relaxing the overlaps of grown spheres away"));
    k.push_back(real("initial.energy", &Scene::initial_energy, "0 (predicted)", 0, 1e12, false,
                     "initial kinetic energy per sphere E*, Maxwellian, shared among initial.components; 0: the balance model's steady state (else 3/2 v_w^2, or 3/2 without shaker)"));
    k.push_back({{"initial.components", "list of strings", "[\"x\", \"y\", \"z\"]", "x, y, z, rx, ry, rz",
                  "velocity components that hold the initial energy (rx, ry, rz: angular, rough spheres)"},
                 [](Scene& s, const toml::node& v) {
                   const auto* list = v.as_array();
                   if (!list || list->empty()) throw Reject{"expected a non-empty list of strings"};
                   s.components.clear();
                   for (const auto& item : *list)
                     s.components.push_back(choice_of(item, {"x", "y", "z", "rx", "ry", "rz"}));
                 },
                 true});
    k.push_back(cycles_or_auto("schedule.equilibration", &Scene::equilibration_cycles,
                               "cycles discarded before averaging; auto: until E*, the x-energy fraction and the virial pressure stop drifting"));
    k.push_back(real("schedule.averaging_cycles", &Scene::averaging_cycles, "0", 0, 1e9, false,
                     "cycles averaged (0: decided by collisions_per_sphere or target_error, else 200)"));
    k.push_back(real("schedule.collisions_per_sphere", &Scene::collisions_per_sphere, "0", 0, 1e9, false,
                     "average until this many sphere-sphere collisions per sphere (whole cycles), and on until the "
                     "errors of E* and Gamma are resolved (up to schedule.max_cycles)"));
    k.push_back(real("schedule.min_averaging_cycles", &Scene::min_averaging_cycles, "50", 0, 1e9, false,
                     "with collisions_per_sphere: average at least this many cycles as well"));
    k.push_back(boolean("schedule.until_resolved", &Scene::until_resolved, "true",
                        "with collisions_per_sphere: average on until the errors of E* and Gamma are resolved; false: "
                        "stop at the collision count (a transient, such as an elastic gas heating up, has no mean to resolve)"));
    k.push_back(real("schedule.target_error", &Scene::target_error, "0", 0, 1, false,
                     "average until the relative standard error of E* is below this, and resolved by blocking"));
    k.push_back(real("schedule.max_cycles", &Scene::max_cycles, "1e5", 1, 1e12, false,
                     "cap on equilibration + averaging cycles in the automatic modes"));
    k.push_back(integer("schedule.samples_per_cycle", &Scene::samples_per_cycle, "20", 1, 100000,
                        "instants per cycle of timeseries.csv and run.h5's observables (and of what the shell shows); "
                        "steady-state means are exact time integrals and do not depend on it"));
    k.push_back(integer("schedule.seed", &Scene::seed, "1", 0, std::numeric_limits<int64_t>::max(),
                        "random seed: the same seed gives the same run bit for bit"));
    k.push_back(real("schedule.equilibration_window", &Scene::equilibration_window, "20", 2, 1e6, false,
                     "window (cycles) of the drift test and of the running mean in the equilibration time"));
    k.push_back(real("schedule.equilibration_tolerance", &Scene::equilibration_tolerance, "0.03", 0, 1, true,
                     "the equilibration time is when the windowed x-energy fraction stays this close to its steady value"));
    k.push_back({{"output.dir", "string", "\"out/<name>\"", "a writable folder", "where the run writes its files"},
                 [](Scene& s, const toml::node& v) {
                   auto x = v.value_exact<std::string>();
                   if (!x || x->empty()) throw Reject{"expected a non-empty string"};
                   s.out_dir = *x;
                 }});
    k.push_back(boolean("output.timeseries", &Scene::timeseries, "true", "write timeseries.csv (one row per sample)"));
    k.push_back(boolean("output.histograms", &Scene::histograms, "true", "accumulate and write velocity histograms"));
    k.push_back(integer("output.histogram_bins", &Scene::histogram_bins, "81", 5, 100000, "bins per velocity histogram"));
    k.push_back(boolean("output.h5md", &Scene::h5md, "true", "write run.h5 (H5MD): observables and particle frames"));
    k.push_back(real("output.trajectory_every", &Scene::trajectory_every, "0", 0, 1e9, false,
                     "cycles between particle frames in run.h5 (0: the final state only)"));
    k.push_back(real("output.checkpoint_every", &Scene::checkpoint_every, "0", 0, 1e9, false,
                     "cycles between checkpoints (checkpoint.h5, for `shaker run --resume`); 0: only when interrupted"));
    k.push_back(boolean("output.profiles", &Scene::profiles, "false", "accumulate box-frame x-profiles of density and energy"));
    k.push_back(integer("output.profile_bins", &Scene::profile_bins, "32", 2, 100000, "bins of the x-profiles"));
    k.push_back(real("render.frames_every", &Scene::frames_every, "0", 0, 1e9, false,
                     "cycles between rendered frames (0: no pictures, VTK is never loaded)"));
    k.push_back(real("render.frames_until", &Scene::frames_until, "0", 0, 1e9, false,
                     "rendered frames only up to this time, in cycles (0: the whole run); the run goes on without pictures"));
    k.push_back({{"render.width", "integer", "1280", "[16, 8192]", "frame width in pixels"},
                 [](Scene& s, const toml::node& v) { s.render.width = static_cast<int>(checked_real(v, 16, 8192, false)); }});
    k.push_back({{"render.height", "integer", "720", "[16, 8192]", "frame height in pixels"},
                 [](Scene& s, const toml::node& v) { s.render.height = static_cast<int>(checked_real(v, 16, 8192, false)); }});
    k.push_back(choice("render.gl", [](Scene& s, const std::string& x) { s.render.gl = x; }, "\"egl\"",
                       {"egl", "x", "osmesa"}, "OpenGL backend: EGL without X (default), an X display, or OSMesa"));
    k.push_back(choice("render.colormap", [](Scene& s, const std::string& x) { s.render.colormap = x; },
                       "\"viridis\"", {"viridis", "inferno", "coolwarm", "jet", "gray"}, "colour map of kinetic energy"));
    k.push_back(choice("render.energy_frame", [](Scene& s, const std::string& x) { s.render.energy_frame = x; },
                       "\"lab\"", {"lab", "box"}, "kinetic energy for colours: lab velocities or relative to the box"));
    k.push_back({{"render.energy_min", "number", "automatic", "any", "lower end of the colour range, one for every frame (automatic: 0; see Pictures)"},
                 [](Scene& s, const toml::node& v) { s.render.energy_min = checked_real(v, -1e300, 1e300, false); }});
    k.push_back({{"render.energy_max", "number", "automatic", "any", "upper end of the colour range, one for every frame (automatic: from the first frame; see Pictures)"},
                 [](Scene& s, const toml::node& v) { s.render.energy_max = checked_real(v, -1e300, 1e300, false); }});
    k.push_back({{"render.chart", "boolean", "true", "true, false", "energy-fraction chart beside the box"},
                 [](Scene& s, const toml::node& v) {
                   auto x = v.value_exact<bool>();
                   if (!x) throw Reject{"expected true or false"};
                   s.render.chart = *x;
                 }});
    k.push_back({{"render.movie", "boolean", "false", "true, false", "encode movie.mp4 from the frames (ffmpeg)"},
                 [](Scene& s, const toml::node& v) {
                   auto x = v.value_exact<bool>();
                   if (!x) throw Reject{"expected true or false"};
                   s.render.movie = *x;
                 }});
    k.push_back({{"render.vtp", "boolean", "false", "true, false", "also write VTK XML frames (.vtp) and a .pvd"},
                 [](Scene& s, const toml::node& v) {
                   auto x = v.value_exact<bool>();
                   if (!x) throw Reject{"expected true or false"};
                   s.render.vtp = *x;
                 }});
    k.push_back({{"render.fps", "number", "25", "(0, 240]", "movie frame rate"},
                 [](Scene& s, const toml::node& v) { s.render.fps = checked_real(v, 0, 240, true); }});
    k.push_back(boolean("debug.check_overlaps", &Scene::check_overlaps, "false",
                        "check every event for overlapping spheres (< sigma_ij (1 - 1e-9)) and escapes"));
    return k;
  }();
  return table;
}

// Whether `name` is the key `pattern` (holding <S> or <ST>) with capital letters in their place;
// they go to `names`.
bool matches(const std::string& pattern, const std::string& name, std::string& names) {
  for (const std::string hole : {"<S>", "<ST>"}) {
    const auto at = pattern.find(hole);
    if (at == std::string::npos) continue;
    const std::size_t width = hole.size() - 2;
    const std::string head = pattern.substr(0, at), tail = pattern.substr(at + hole.size());
    if (name.size() != head.size() + width + tail.size() || name.rfind(head, 0) != 0 ||
        name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
      return false;
    names = name.substr(head.size(), width);
    return std::all_of(names.begin(), names.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
  }
  return false;
}

const Key* find_key(const std::string& name, std::string* names = nullptr) {
  std::string found;
  for (const auto& k : keys()) {
    if (k.doc.key == name) return &k;
    if (k.set_named && matches(k.doc.key, name, found)) {
      if (names) *names = found;
      return &k;
    }
  }
  return nullptr;
}

std::string suggestion(const std::string& name) {
  // species.B.sgima: among the species' keys, for the species as written.
  if (name.rfind("species.", 0) == 0) {
    std::vector<std::string> leaves;
    for (const auto& k : keys())
      if (k.doc.key.rfind("species.<S>.", 0) == 0) leaves.push_back(k.doc.key.substr(12));
    const auto dot = name.find('.', 8);
    const std::string table = name.substr(0, dot);
    const bool named = dot == 9 && table[8] >= 'A' && table[8] <= 'Z';
    if (!named) return " (species are the tables [species.A], [species.B], ...: one capital letter each, in order)";
    if (const std::string near = closest_name(name.substr(dot + 1), leaves); !near.empty() && dot + 1 < name.size())
      return fmt::format(" (did you mean {}.{}?)", table, near);
    return fmt::format(" ([{}] takes {})", table, fmt::join(leaves, ", "));
  }
  const auto dot = name.rfind('.');
  const std::string section = dot == std::string::npos ? "" : name.substr(0, dot);
  const std::string leaf = name.substr(dot + 1);
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const auto& k : keys()) all.push_back(k.doc.key);
    return all;
  }();
  std::vector<std::string> in_section;
  for (const auto& k : keys()) {
    const auto kdot = k.doc.key.rfind('.');
    // The right key in the wrong table: [system] lambda = 1.
    if (k.doc.key.substr(kdot + 1) == leaf) return " (did you mean " + k.doc.key + "?)";
    if (k.doc.key.substr(0, kdot) == section) in_section.push_back(k.doc.key.substr(kdot + 1));
  }
  if (const std::string near = closest_name(name, names); !near.empty()) return " (did you mean " + near + "?)";
  if (!in_section.empty()) return fmt::format(" ([{}] takes {})", section, fmt::join(in_section, ", "));
  return " (see docs/scenes.md for the keys)";
}

// Flattens nested tables into dotted keys; lists stay leaves.
void flatten(const toml::table& table, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, v] : table) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) flatten(*sub, name, out);
    else out.emplace_back(name, &v);
  }
}

std::string value_text(const toml::node& node) {
  if (auto d = node.value_exact<double>()) return fmt::format("{}", *d);  // shortest round trip
  std::ostringstream os;
  node.visit([&](auto&& x) { os << x; });
  std::string s = os.str();
  // toml++ prints strings quoted, in single quotes where it can: labels and folders want the text.
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) s = s.substr(1, s.size() - 2);
  return s;
}

// A value as TOML source text (strings quoted), which --set reads back to the same value.
std::string toml_text(const toml::node& node) {
  if (auto d = node.value_exact<double>()) return fmt::format("{}", *d);  // shortest round trip
  std::ostringstream os;
  node.visit([&](auto&& x) { os << x; });
  return os.str();
}

// The species of a mixture, checked as a whole, and what they decide: the number of spheres, and
// the density when system.packing_fraction sets it. One species stands for system.N.
void finish_species(Scene& s, const std::set<std::string>& given, const std::string& file) {
  if (given.count("system.rho") && s.packing_fraction_key)
    throw SceneError(file, "system.packing_fraction", "set either system.rho or system.packing_fraction, not both");
  for (const auto* table : {&s.pair_eps, &s.pair_beta})
    for (const auto& [pair, value] : *table) {
      const std::string key = fmt::format("system.{}_{}", table == &s.pair_eps ? "eps" : "beta", pair);
      if (s.species.empty()) throw SceneError(file, key, "a pair's restitution needs [species] tables (a mixture)");
      for (char name : pair)
        if (static_cast<std::size_t>(name - 'A') >= s.species.size())
          throw SceneError(file, key, fmt::format("no species {} (the scene has [species.A] to [species.{}])", name,
                                                  s.species.back().name));
    }
  if (s.species.empty()) {
    if (s.packing_fraction_key) s.rho = 6 * *s.packing_fraction_key / M_PI;
    return;
  }
  if (given.count("system.N"))
    throw SceneError(file, "system.N", "a scene with [species] tables counts its spheres per species "
                                       "(species.A.N, species.B.N, ...): remove system.N");
  for (std::size_t k = 0; k < s.species.size(); ++k) {
    const SpeciesScene& sp = s.species[k];
    const std::string expected(1, static_cast<char>('A' + k));
    if (sp.name != expected)
      throw SceneError(file, "species." + sp.name,
                       fmt::format("species are named A, B, C, ... in order, and species {} is missing", expected));
    if (sp.n == 0) throw SceneError(file, "species." + sp.name + ".N", "missing: every species needs its number of spheres");
  }
  const SpeciesScene& a = s.species.front();
  if (a.sigma != 1)
    throw SceneError(file, "species.A.sigma", fmt::format("{} is not 1: species A sets the unit of length (sigma_A = 1); "
                                                          "give the other species' diameters in it", a.sigma));
  if (a.m && *a.m != 1)
    throw SceneError(file, "species.A.m", fmt::format("{} is not 1: species A sets the unit of mass (m_A = 1); "
                                                      "give the other species' masses in it", *a.m));
  long total = 0;
  double volume = 0;  // sum N_s sigma_s^3
  for (const SpeciesScene& sp : s.species) {
    total += sp.n;
    volume += static_cast<double>(sp.n) * sp.sigma * sp.sigma * sp.sigma;
  }
  if (total > 100'000'000)
    throw SceneError(file, "species." + s.species.back().name + ".N",
                     fmt::format("{} spheres in all, more than 100000000", total));
  s.n = total;
  if (s.packing_fraction_key) s.rho = *s.packing_fraction_key * static_cast<double>(total) / (M_PI / 6 * volume);
  if (s.species.size() == 1) {  // one species: system.N's scene, with its restitutions
    if (auto it = s.pair_eps.find("AA"); it != s.pair_eps.end()) s.restitution.eps = it->second;
    if (auto it = s.pair_beta.find("AA"); it != s.pair_beta.end()) s.restitution.beta = it->second;
    if (a.eps_w) s.restitution.eps_w = *a.eps_w;
    if (a.beta_w) s.restitution.beta_w = *a.beta_w;
  }
}

// Checks that the parameters fit together (beyond each key's own range).
void check_consistency(const Scene& s, const std::string& file) {
  if (s.x_boundary == Boundary::Periodic && s.law != ShakerLaw::None)
    throw SceneError(file, "system.x_boundary", "a periodic x axis needs shaker.law = \"none\" (the shaker moves the x-walls)");
  if (s.wall_timing == WallTiming::Band && s.law != ShakerLaw::Sawtooth)
    throw SceneError(file, "system.wall_timing", "the band procedure needs shaker.law = \"sawtooth\" (it is the paper's rule for a saw-tooth)");
  if (s.cell_size != 0 && s.cell_size < 1)
    throw SceneError(file, "system.cell_size", fmt::format("{} is below sigma = 1", s.cell_size));
  const double L = s.box_side();
  const bool any_periodic = s.x_boundary == Boundary::Periodic || s.lateral == Boundary::Periodic;
  const std::string density_key = s.packing_fraction_key ? "system.packing_fraction" : "system.rho";
  double widest = 1;  // the largest diameter
  for (const SpeciesScene& k : s.species) widest = std::max(widest, k.sigma);
  if (s.mixture() && any_periodic && L < 3 * widest)
    throw SceneError(file, density_key, fmt::format("a periodic axis needs L >= 3 times the largest diameter ({} sigma); "
                                                    "N = {} at rho = {} gives L = {:.4g}", widest, s.n, s.rho, L));
  if (any_periodic && L < 3)
    throw SceneError(file, "system.N", fmt::format("a periodic axis needs L >= 3 sigma; N = {} at rho = {} gives L = {:.4g}", s.n, s.rho, L));
  if (!any_periodic && L < widest)
    throw SceneError(file, density_key, fmt::format("the box side L = {:.4g} is smaller than a sphere", L));
  const bool rough = s.rough();
  for (const auto& c : s.components)
    if (c[0] == 'r' && !rough)
      throw SceneError(file, "initial.components", fmt::format("'{}' needs rough spheres (system.beta or beta_w > -1)", c));
  const int criteria = (s.averaging_cycles > 0) + (s.collisions_per_sphere > 0) + (s.target_error > 0);
  if (criteria > 1)
    throw SceneError(file, "schedule", "set only one of averaging_cycles, collisions_per_sphere, target_error");
  if (s.render.energy_min >= s.render.energy_max)
    throw SceneError(file, "render.energy_min", "must be below render.energy_max");
}

// A clash of keys is --set's doing when --set gave the key the error names or, for a clash within
// a table (the error names the table), one of the table's keys its reason names.
std::string clash_origin(const Scene& s, const SceneError& e) {
  for (const auto& k : s.set_keys)
    if (k == e.key || (k.rfind(e.key + ".", 0) == 0 && e.reason.find(k.substr(e.key.size() + 1)) != std::string::npos))
      return "--set";
  return e.file;
}

Scene build_scene(const std::vector<std::pair<std::string, const toml::node*>>& leaves,
                  const std::string& file, const std::vector<std::string>& set_keys) {
  Scene s;
  s.source = file;
  s.set_keys = set_keys;
  s.name = std::filesystem::path(file).stem().string();
  std::set<std::string> given;
  for (const auto& [name, node] : leaves) {
    if (name.rfind("sweep.", 0) == 0) continue;
    std::string names;
    const Key* key = find_key(name, &names);
    if (!key) throw SceneError(s.origin(name), name, "unknown key" + suggestion(name));
    try {
      if (key->set_named) key->set_named(s, names, *node);
      else key->set(s, *node);
    } catch (const Reject& r) {
      throw SceneError(s.origin(name), name, r.reason);
    }
    given.insert(name);
  }
  try {
    finish_species(s, given, file);
    check_consistency(s, file);
  } catch (const SceneError& e) {
    throw SceneError(clash_origin(s, e), e.key, e.reason);
  }
  if (s.out_dir.empty()) s.out_dir = std::filesystem::path("out") / s.name;
  return s;
}

}  // namespace

const std::vector<KeyDoc>& scene_keys() {
  static const std::vector<KeyDoc> docs = [] {
    std::vector<KeyDoc> d;
    for (const auto& k : keys()) d.push_back(k.doc);
    return d;
  }();
  return docs;
}

std::vector<SweepPoint> parse_scene(const std::string& text, const std::string& file,
                                    const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw SceneError(file, "", fmt::format("line {}: {}", e.source().begin.line, e.description()));
  }
  // --set key=value: the value is read as TOML, or taken as a string when it is not TOML.
  std::vector<toml::table> override_tables;
  override_tables.reserve(overrides.size());
  std::map<std::string, const toml::node*> set_nodes;
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw SceneError("--set", o, "expected key=value");
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    if (!find_key(key) && key.rfind("sweep.", 0) != 0)
      throw SceneError("--set", key, "unknown key" + suggestion(key));
    toml::table t;
    try {
      t = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      t = toml::table{{"v", value}};
    }
    override_tables.push_back(std::move(t));
    set_nodes[key] = override_tables.back().get("v");
  }
  std::vector<std::string> set_keys;
  for (const auto& [key, node] : set_nodes) set_keys.push_back(key);
  auto origin = [&](const std::string& key) {
    return std::find(set_keys.begin(), set_keys.end(), key) != set_keys.end() ? std::string("--set") : file;
  };
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(root, "", leaves);
  // A --set that replaces a swept list reshapes the sweep (--set schedule.seed=13 runs one of
  // its points): the file's labels then no longer fit, and the points are named afresh.
  const bool labels_set = set_nodes.count("sweep.labels") > 0;
  bool reshaped = false;
  for (auto& [name, node] : leaves)
    if (auto it = set_nodes.find(name); it != set_nodes.end()) {
      reshaped = reshaped || (node->is_array() && name != "sweep.labels");
      node = it->second;
      set_nodes.erase(it);
    }
  for (const auto& [name, node] : set_nodes) leaves.emplace_back(name, node);

  // Sweep axes: list values of keys that are not lists themselves.
  bool zip = false;
  std::int64_t replicas = 1;  // seeds per point: schedule.seed, seed + 1, ...
  std::vector<std::string> labels;
  std::vector<std::size_t> axes;
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    const auto& [name, node] = leaves[k];
    if (name == "sweep.zip") {
      auto z = node->value_exact<bool>();
      if (!z) throw SceneError(origin(name), name, "expected true or false");
      zip = *z;
    } else if (name == "sweep.labels") {
      const auto* list = node->as_array();
      if (!list) throw SceneError(origin(name), name, "expected a list of strings");
      for (const auto& item : *list) {
        auto x = item.value_exact<std::string>();
        if (!x) throw SceneError(origin(name), name, "expected a list of strings");
        labels.push_back(*x);
      }
    } else if (name == "sweep.replicas") {
      auto r = node->value_exact<std::int64_t>();
      if (!r || *r < 1 || *r > 100000) throw SceneError(origin(name), name, "expected a whole number of seeds per point, 1 to 100000");
      replicas = *r;
    } else if (name.rfind("sweep.", 0) == 0) {
      throw SceneError(origin(name), name, "unknown key (sweep takes zip, labels and replicas)");
    } else if (node->is_array()) {
      const Key* key = find_key(name);
      if (!key) throw SceneError(origin(name), name, "unknown key" + suggestion(name));
      if (!key->is_list) {
        if (node->as_array()->empty()) throw SceneError(origin(name), name, "an empty list gives no sweep points");
        axes.push_back(k);
      }
    }
  }
  std::size_t points = 1;
  if (zip) {
    if (axes.empty()) throw SceneError(origin("sweep.zip"), "sweep.zip", "no key holds a list");
    points = leaves[axes[0]].second->as_array()->size();
    for (std::size_t a : axes)
      if (leaves[a].second->as_array()->size() != points)
        throw SceneError(origin(leaves[a].first), leaves[a].first,
                         fmt::format("has {} values, but {} has {} (sweep.zip needs equal lengths)",
                                     leaves[a].second->as_array()->size(), leaves[axes[0]].first, points));
  } else {
    for (std::size_t a : axes) points *= leaves[a].second->as_array()->size();
  }
  // Every point is a scene built here, and a product of long lists grows fast (four lists of
  // Table 1's 27 values without sweep.zip are 531441 points, 10 s to build): refuse a sweep no
  // machine here would run, before building it (counted in floating point: no overflow).
  constexpr double kMostPoints = 10000;
  double total = static_cast<double>(replicas);
  std::vector<std::string> factors;
  for (std::size_t a : axes) {
    const std::size_t size = leaves[a].second->as_array()->size();
    if (!zip || a == axes.front()) total *= static_cast<double>(size);
    if (!zip) factors.push_back(fmt::format("{}", size));
  }
  if (zip) factors.push_back(fmt::format("{} zipped", points));
  if (replicas > 1) factors.push_back(fmt::format("{} replicas", replicas));
  if (total > kMostPoints) {
    const std::string key = axes.empty() ? std::string("sweep.replicas") : leaves[axes[0]].first;
    throw SceneError(origin(key), key,
                     fmt::format("the sweep would have {:.0f} points ({}), more than the {:.0f} it may hold{}", total,
                                 fmt::join(factors, " x "), kMostPoints,
                                 zip || axes.size() < 2 ? "" : " (sweep.zip = true reads lists of one length in parallel)"));
  }
  if (!labels.empty() && labels.size() != points) {
    if (!reshaped || labels_set)
      throw SceneError(origin("sweep.labels"), "sweep.labels", fmt::format("has {} labels for {} points", labels.size(), points));
    labels.clear();
  }

  // sweep.replicas = R runs every point with R seeds, schedule.seed on: the seed becomes one
  // more swept key, so the sweep's tables pool each point's replicas (replicas.csv).
  const auto seed_leaf = std::find_if(leaves.begin(), leaves.end(), [](const auto& l) { return l.first == "schedule.seed"; });
  std::vector<toml::table> seed_tables;
  if (replicas > 1) {
    if (seed_leaf != leaves.end() && seed_leaf->second->is_array())
      throw SceneError(origin("sweep.replicas"), "sweep.replicas", "schedule.seed is swept already: give one or the other");
    std::int64_t first = 1;
    if (seed_leaf != leaves.end()) {
      const auto v = seed_leaf->second->value_exact<std::int64_t>();
      if (!v || *v < 0) throw SceneError(origin("schedule.seed"), "schedule.seed", "expected a whole number >= 0");
      first = *v;
    }
    if (first > std::numeric_limits<std::int64_t>::max() - replicas)
      throw SceneError(origin("sweep.replicas"), "sweep.replicas", "the seeds would pass the largest schedule.seed");
    for (std::int64_t r = 0; r < replicas; ++r) seed_tables.push_back(toml::table{{"v", first + r}});
  }
  const std::size_t seed_index = seed_leaf == leaves.end() ? leaves.size() : static_cast<std::size_t>(seed_leaf - leaves.begin());

  std::vector<SweepPoint> out;
  const std::size_t runs = points * static_cast<std::size_t>(replicas);
  for (std::size_t p = 0; p < points; ++p)
    for (std::size_t r = 0; r < static_cast<std::size_t>(replicas); ++r) {
      auto point_leaves = leaves;
      SweepPoint sp;
      std::size_t rest = p;
      for (std::size_t a : axes) {
        const auto* list = leaves[a].second->as_array();
        const std::size_t idx = zip ? p : rest % list->size();
        if (!zip) rest /= list->size();
        point_leaves[a].second = list->get(idx);
        sp.varied.emplace_back(leaves[a].first, value_text(*list->get(idx)));
      }
      if (replicas > 1) {
        const toml::node* seed = seed_tables[r].get("v");
        if (seed_index < point_leaves.size()) point_leaves[seed_index].second = seed;
        else point_leaves.emplace_back("schedule.seed", seed);
        sp.varied.emplace_back("schedule.seed", value_text(*seed));
      }
      sp.scene = build_scene(point_leaves, file, set_keys);
      for (const auto& [key, node] : point_leaves)
        if (key.rfind("sweep.", 0) != 0) sp.scene.settings.push_back(key + "=" + toml_text(*node));
      const std::string seed_part = replicas > 1 ? "seed=" + sp.varied.back().second : "";
      if (!labels.empty()) sp.label = labels[p] + (replicas > 1 ? "," + seed_part : "");
      else if (axes.empty()) sp.label = replicas > 1 ? seed_part : sp.scene.name;
      else {
        std::vector<std::string> parts;
        for (const auto& [k, v] : sp.varied) parts.push_back(k.substr(k.rfind('.') + 1) + "=" + v);
        sp.label = fmt::format("{}", fmt::join(parts, ","));
      }
      if (runs > 1) {
        // Each point writes into its own folder below the scene's.
        sp.scene.out_dir = sp.scene.out_dir / sp.label;
      }
      out.push_back(std::move(sp));
    }
  return out;
}

std::vector<SweepPoint> load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) throw SceneError(file.string(), "", "cannot be opened (does it exist?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file.string(), overrides);
}

std::vector<std::string> run_settings(const Scene& scene) {
  std::vector<std::string> settings = scene.settings;
  std::erase_if(settings, [](const std::string& s) { return s.rfind("output.dir=", 0) == 0; });
  std::sort(settings.begin(), settings.end());
  return settings;
}

Scene load_single_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  auto points = load_scene(file, overrides);
  if (points.size() != 1)
    throw SceneError(file.string(), "", fmt::format("is a sweep of {} points: use `shaker sweep`", points.size()));
  return points.front().scene;
}

}  // namespace shaker
