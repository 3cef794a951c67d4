// The bracketing root finders on functions with known roots.
#include <cmath>

#include <catch2/catch.hpp>

#include "shaker/theory.hpp"

using namespace shaker::theory;
using Catch::Matchers::WithinRel;

TEST_CASE("Brent's method finds known roots to the requested relative tolerance", "[theory][root]") {
  const Root dottie = brent_root([](double x) { return std::cos(x) - x; }, 0.0, 1.0, 1e-12);
  REQUIRE(dottie.found);
  CHECK_THAT(dottie.x, WithinRel(0.7390851332151607, 2e-12));
  CHECK(dottie.evaluations < 20);  // superlinear, not bisection's ~40

  const Root cube = brent_root([](double x) { return x * x * x - 2.0; }, 0.0, 5.0, 1e-12);
  REQUIRE(cube.found);
  CHECK_THAT(cube.x, WithinRel(std::cbrt(2.0), 2e-12));

  // A root at an end of the bracket, and a function that is flat near its root.
  const Root at_end = brent_root([](double x) { return x - 3.0; }, 3.0, 4.0, 1e-12);
  REQUIRE(at_end.found);
  CHECK(at_end.x == 3.0);
  const Root flat = brent_root([](double x) { return std::pow(x - 1.0, 5); }, 0.0, 3.0, 1e-12);
  REQUIRE(flat.found);
  // The residual is tiny far from the root, but the sign change still pins it down.
  CHECK_THAT(flat.x, WithinRel(1.0, 1e-11));
  // A step function: only bisection can converge, and must.
  const Root step = brent_root([](double x) { return x < 0.3 ? -1.0 : 1.0; }, 0.0, 1.0, 1e-12);
  REQUIRE(step.found);
  CHECK_THAT(step.x, WithinRel(0.3, 1e-11));
}

TEST_CASE("Brent's method reports a missing sign change", "[theory][root]") {
  const Root none = brent_root([](double x) { return x * x + 1.0; }, -1.0, 1.0, 1e-12);
  CHECK_FALSE(none.found);
  CHECK(std::isnan(none.x));
  CHECK_THAT(none.message, Catch::Matchers::Contains("no sign change"));
}

TEST_CASE("Bracket search widens geometrically to the root, or says there is none", "[theory][root]") {
  const Root far = bracket_and_solve([](double x) { return std::log(x / 7.5e12); }, 1.0, 2.0, 1e-12);
  REQUIRE(far.found);
  CHECK_THAT(far.x, WithinRel(7.5e12, 2e-12));
  const Root near = bracket_and_solve([](double x) { return 1e-9 - x; }, 1.0, 2.0, 1e-12);
  REQUIRE(near.found);
  CHECK_THAT(near.x, WithinRel(1e-9, 2e-12));
  const Root none = bracket_and_solve([](double x) { return 1.0 + x; }, 1.0, 2.0, 1e-12, 1e-6, 1e6);
  CHECK_FALSE(none.found);
  CHECK_THAT(none.message, Catch::Matchers::Contains("no sign change"));
}
