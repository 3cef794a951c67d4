// Every documented scene error names the file, the key and the reason.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "engine/initial_state.hpp"
#include "shaker/run.hpp"
#include "shaker/scene.hpp"

using namespace shaker;

namespace {
// The SceneError of parsing `toml` (with `sets`), or fails the test.
SceneError error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
  try {
    const auto points = parse_scene(toml, "bad.toml", sets);
    for (const auto& p : points) make_initial_state(p.scene);
  } catch (const SceneError& e) {
    return e;
  }
  FAIL("no SceneError for:\n" << toml);
  throw;
}
}  // namespace

TEST_CASE("scene errors name the file, the key and the reason", "[scene]") {
  struct Case {
    const char* toml;
    const char* key;
    const char* reason;
  };
  const Case cases[] = {
      {"[system]\nrhoo = 0.5\n", "system.rhoo", "unknown key (did you mean system.rho?)"},
      {"[sistem]\nN = 5\n", "sistem.N", "did you mean system.N"},
      {"[shaker]\nlamda = 1\n", "shaker.lamda", "did you mean shaker.lambda?"},
      {"[system]\nlambda = 1\n", "system.lambda", "did you mean shaker.lambda?"},
      // Nothing near: the table's own keys.
      {"[render]\nenabled = true\n", "render.enabled", "([render] takes frames_every, frames_until, width,"},
      {"[wobble]\nhard = 1\n", "wobble.hard", "see docs/scenes.md for the keys"},
      {"[system]\nN = \"many\"\n", "system.N", "expected an integer"},
      {"[system]\nN = 0\n", "system.N", "outside [1,"},
      {"[system]\nN = 2.5\n", "system.N", "expected an integer"},
      // Whole floats beyond int64 (found by the fuzzer: the cast was undefined).
      {"[system]\nN = 66668666666666666666666666660.5500\n", "system.N", "outside [1,"},
      {"[system]\nN = -1e300\n", "system.N", "outside [1,"},
      {"[schedule]\nseed = 1e19\n", "schedule.seed", "outside [0,"},
      {"[schedule]\nseed = 9223372036854775808.0\n", "schedule.seed", "outside [0,"},
      {"[system]\neps = 1.5\n", "system.eps", "outside [0, 1]"},
      {"[system]\neps = -0.1\n", "system.eps", "outside [0, 1]"},
      {"[system]\nbeta = 2\n", "system.beta", "outside [-1, 1]"},
      {"[system]\nrho = nan\n", "system.rho", "NaN"},
      {"[system]\nrho = inf\n", "system.rho", "infinite"},
      {"[system]\nrho = 0\n", "system.rho", "outside (0"},
      {"[system]\nrho = 1.3\nN = 500\n", "system.rho", "out of reach of the lattice"},
      {"[system]\nrho = 1.2\n[initial]\nplacement = \"random\"\n", "system.rho", "out of reach of random placement"},
      {"[shaker]\nlaw = \"square\"\n", "shaker.law", "not one of: sawtooth, sine, none"},
      {"[system]\nx_boundary = \"periodic\"\n", "system.x_boundary", "needs shaker.law = \"none\""},
      {"[system]\nN = 4\nlateral = \"periodic\"\n", "system.N", "L >= 3 sigma"},
      {"[initial]\ncomponents = [\"rz\"]\n", "initial.components", "needs rough spheres"},
      {"[initial]\ncomponents = [\"w\"]\n", "initial.components", "not one of"},
      {"[schedule]\nequilibration = \"soon\"\n", "schedule.equilibration", "neither a number nor \"auto\""},
      {"[schedule]\naveraging_cycles = 10\ntarget_error = 0.01\n", "schedule", "only one of"},
      {"[system]\nrho = [0.1, 0.2]\nN = [100, 200, 300]\n[sweep]\nzip = true\n", "system.rho", "equal lengths"},
      {"[system]\nrho = [0.1, 0.2]\n[sweep]\nlabels = [\"a\"]\n", "sweep.labels", "1 labels for 2 points"},
      {"[system]\nN = 5\n[[oops]]\n", "oops", "unknown key"},
      {"[system]\nN = \n", "", "line 2"},
  };
  for (const Case& c : cases) {
    INFO(c.toml);
    const SceneError e = error_of(c.toml);
    CHECK(e.file == "bad.toml");
    CHECK(e.key == c.key);
    CHECK_THAT(e.what(), Catch::Contains(c.reason));
    CHECK_THAT(e.what(), Catch::Contains("bad.toml"));
  }
}

TEST_CASE("command-line overrides (--set) reach any key and are validated like the file", "[scene]") {
  const auto points = parse_scene("[system]\nN = 100\n", "s.toml", {"system.N=200", "shaker.lambda=0.25", "output.dir=/tmp/x"});
  REQUIRE(points.size() == 1);
  CHECK(points[0].scene.n == 200);
  CHECK(points[0].scene.lambda == 0.25);
  CHECK(points[0].scene.out_dir == "/tmp/x");
  const SceneError e = error_of("[system]\nN = 100\n", {"system.eps=2"});
  CHECK(e.key == "system.eps");
  CHECK(error_of("", {"system.nn=2"}).key == "system.nn");
  CHECK(error_of("", {"noequals"}).reason == "expected key=value");
}

TEST_CASE("an error in a value given by --set names --set instead of the scene file", "[scene]") {
  struct Case {
    const char* toml;
    std::vector<std::string> sets;
    const char* file;  // where the error says the value came from
    const char* key;
    const char* reason;
  };
  const Case cases[] = {
      {"[system]\nN = 100\n", {"system.eps=2"}, "--set", "system.eps", "2 is outside [0, 1]"},
      // The file's value is still the file's, whatever else --set gives.
      {"[system]\neps = 2\n", {"system.N=100"}, "bad.toml", "system.eps", "2 is outside [0, 1]"},
      // --set over a value of the file.
      {"[system]\nbeta = 0\n", {"system.beta=3"}, "--set", "system.beta", "3 is outside [-1, 1]"},
      {"", {"system.N=\"many\""}, "--set", "system.N", "expected an integer"},
      // A list --set gives is a sweep: its bad point is still --set's.
      {"", {"system.rho=[0.5, 0]"}, "--set", "system.rho", "outside (0"},
      {"", {"system.rho=[]"}, "--set", "system.rho", "an empty list"},
      {"", {"sweep.zip=3"}, "--set", "sweep.zip", "expected true or false"},
      {"", {"sweep.wobble=1"}, "--set", "sweep.wobble", "unknown key"},
      // Keys that do not fit together: the one the error names, or for a clash within a table,
      // one the reason names.
      {"", {"system.x_boundary=\"periodic\""}, "--set", "system.x_boundary", "needs shaker.law = \"none\""},
      {"[system]\nx_boundary = \"periodic\"\n", {"system.N=200"}, "bad.toml", "system.x_boundary", "needs shaker.law"},
      {"[schedule]\naveraging_cycles = 10\n", {"schedule.target_error=0.01"}, "--set", "schedule", "only one of"},
      {"[schedule]\naveraging_cycles = 10\ntarget_error = 0.01\n", {"schedule.seed=2"}, "bad.toml", "schedule", "only one of"},
      // A density the placement cannot reach is found when the initial state is made.
      {"", {"system.rho=1.3"}, "--set", "system.rho", "out of reach of the lattice"},
      {"[system]\nrho = 1.3\n", {"system.eps=0.5"}, "bad.toml", "system.rho", "out of reach of the lattice"},
  };
  for (const Case& c : cases) {
    INFO(c.toml << " --set " << c.sets.front());
    const SceneError e = error_of(c.toml, c.sets);
    CHECK(e.file == c.file);
    CHECK(e.key == c.key);
    CHECK_THAT(e.reason, Catch::Contains(c.reason));
    CHECK_THAT(e.what(), Catch::StartsWith(std::string(c.file) + ": " + c.key + ": "));
  }
}

TEST_CASE("lists make a sweep: product by default, zip on request", "[scene]") {
  const auto product = parse_scene("[system]\nrho = [0.1, 0.2]\neps = [0.5, 0.7, 0.9]\n", "s.toml");
  CHECK(product.size() == 6);
  const auto zip = parse_scene("name = \"t\"\n[system]\nrho = [0.1, 0.2]\nN = [100, 500]\n[sweep]\nzip = true\nlabels = [\"run1\", \"run2\"]\n", "s.toml");
  REQUIRE(zip.size() == 2);
  CHECK(zip[1].scene.n == 500);
  CHECK(zip[1].scene.rho == 0.2);
  CHECK(zip[1].label == "run2");
  CHECK(zip[1].scene.out_dir == std::filesystem::path("out/t/run2"));
  // Points are named by their values, strings without their quotes (the label is a folder name).
  const auto named = parse_scene("[schedule]\nequilibration = [\"auto\", 30]\nseed = [1, 2]\n", "s.toml");
  REQUIRE(named.size() == 4);
  CHECK(named[0].label == "equilibration=auto,seed=1");
  CHECK(named[3].label == "equilibration=30,seed=2");
  CHECK(named[0].scene.out_dir.filename() == "equilibration=auto,seed=1");
  // A list-valued key is not a sweep axis.
  CHECK(parse_scene("[initial]\ncomponents = [\"x\", \"z\"]\n", "s.toml").size() == 1);
  // --set on a swept key runs fewer points: the file's labels no longer fit and are dropped,
  // so one seed of a labelled seed sweep runs on its own (shaker run SWEEP --set schedule.seed=3).
  const char* seeds = "name = \"s\"\n[sweep]\nlabels = [\"a\", \"b\", \"c\"]\n[schedule]\nseed = [1, 2, 3]\n";
  const auto one = parse_scene(seeds, "s.toml", {"schedule.seed=3"});
  REQUIRE(one.size() == 1);
  CHECK(one[0].scene.seed == 3);
  CHECK(one[0].label == "s");
  CHECK(one[0].scene.out_dir == std::filesystem::path("out/s"));
  CHECK(parse_scene(seeds, "s.toml", {"schedule.seed=[5, 6]"})[1].label == "seed=6");
  // Labels given with --set must still fit.
  CHECK(error_of(seeds, {"schedule.seed=3", "sweep.labels=[\"x\", \"y\"]"}).key == "sweep.labels");
}

TEST_CASE("sweep.replicas runs every point with that many seeds, from schedule.seed on", "[scene]") {
  const char* text = "name = \"t\"\n[sweep]\nzip = true\nreplicas = 3\nlabels = [\"run1\", \"run2\"]\n"
                     "[system]\nrho = [0.1, 0.2]\nN = [100, 500]\n[schedule]\nseed = 7\n";
  const auto points = parse_scene(text, "s.toml");
  REQUIRE(points.size() == 6);
  CHECK(points[0].label == "run1,seed=7");
  CHECK(points[2].label == "run1,seed=9");
  CHECK(points[3].label == "run2,seed=7");
  CHECK(points[4].scene.seed == 8);
  CHECK(points[4].scene.n == 500);
  CHECK(points[4].scene.out_dir == std::filesystem::path("out/t/run2,seed=8"));
  CHECK(points[4].varied.back() == std::pair<std::string, std::string>("schedule.seed", "8"));
  // The seed is in the settings that name a run (a resumed sweep matches its folders by them).
  CHECK(std::count(points[4].scene.settings.begin(), points[4].scene.settings.end(), "schedule.seed=8") == 1);
  // Without other swept keys the points are named by their seed; without schedule.seed they start at 1.
  const auto plain = parse_scene("name = \"p\"\n[sweep]\nreplicas = 2\n", "s.toml");
  REQUIRE(plain.size() == 2);
  CHECK(plain[1].label == "seed=2");
  CHECK(plain[1].scene.seed == 2);
  CHECK(plain[1].scene.out_dir == std::filesystem::path("out/p/seed=2"));
  CHECK(parse_scene("name = \"p\"\n[sweep]\nreplicas = 1\n", "s.toml").size() == 1);
  // --set sweep.replicas=4 on a plain scene.
  CHECK(parse_scene("name = \"p\"\n", "s.toml", {"sweep.replicas=4"}).size() == 4);
  // A seed list and replicas at once, or a count that is not a whole number >= 1, are refused.
  const auto listed = error_of("[sweep]\nreplicas = 2\n[schedule]\nseed = [1, 2]\n");
  CHECK(listed.key == "sweep.replicas");
  CHECK_THAT(listed.reason, Catch::Contains("schedule.seed is swept already"));
  CHECK(error_of("[sweep]\nreplicas = 0\n").key == "sweep.replicas");
  CHECK(error_of("[sweep]\nreplicas = 2.5\n").key == "sweep.replicas");
  // A sweep of more than 10000 points is refused before any is built, lists or replicas.
  CHECK_THAT(error_of("[sweep]\nreplicas = 20000\n").reason, Catch::Contains("20000 points (20000 replicas)"));
  const auto big = error_of("[sweep]\nreplicas = 2\n[system]\nrho = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95]\n"
                            "eps = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95]\n"
                            "eps_w = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95]\n"
                            "[shaker]\nlambda = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95]\n");
  CHECK_THAT(big.reason, Catch::Contains("20000 points (10 x 10 x 10 x 10 x 2 replicas)"));
  CHECK_THAT(big.reason, Catch::Contains("sweep.zip = true"));
  CHECK(parse_scene("[system]\nrho = [0.1, 0.2]\n[sweep]\nreplicas = 5000\n", "s.toml").size() == 10000);
}

TEST_CASE("every scene key is documented in docs/scenes.md", "[scene]") {
  std::ifstream in(SHAKER_SOURCE_DIR "/docs/scenes.md");
  REQUIRE(in);
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& k : scene_keys()) {
    INFO(k.key);
    CHECK_THAT(doc, Catch::Contains("`" + k.key + "`"));
  }
}

TEST_CASE("every shipped scene parses and its density is reachable", "[scene]") {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(SHAKER_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path());
    ++files;
    std::vector<SweepPoint> points;
    REQUIRE_NOTHROW(points = load_scene(entry.path()));
    for (const auto& p : points) CHECK_NOTHROW(make_initial_state(p.scene));
  }
  CHECK(files >= 2);
}

TEST_CASE("an unwritable output folder is a clear error before anything runs", "[scene]") {
  Scene s = parse_scene("[system]\nN = 10\nrho = 0.1\n", "s.toml").front().scene;
  s.out_dir = "/proc/shaker-cannot-write-here";
  try {
    run_scene(s);
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK(e.key == "output.dir");
    CHECK_THAT(e.what(), Catch::Contains("cannot write"));
  }
}
