// Scaling laws (13)-(18): identity at E* = E+, and the stated powers of E*/E+.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "shaker/theory.hpp"

using namespace shaker::theory;
using Catch::Matchers::WithinRel;

TEST_CASE("Scaling laws return the hard-sphere values at E* = E+ = 3/2", "[theory][scaling]") {
  const double rho = 1.5 / std::numbers::pi;  // y = 1/4
  const ScalingLaws laws = scaling_laws(rho, 1.5);
  const Transport hs = enskog(rho);
  // p+ = rho Z = 83/(18 pi); S+ = 5/2 - ln(1.5/pi) - 13/9.
  CHECK_THAT(laws.p_star, WithinRel(83.0 / (18.0 * std::numbers::pi), 1e-14));
  CHECK_THAT(laws.S_star, WithinRel(2.5 - std::log(1.5 / std::numbers::pi) - 13.0 / 9.0, 1e-14));
  CHECK_THAT(laws.kappa_star, WithinRel(hs.kappa, 1e-14));
  CHECK_THAT(laws.D_star, WithinRel(hs.D, 1e-14));
  CHECK_THAT(laws.eta_star, WithinRel(hs.eta, 1e-14));
}

TEST_CASE("Scaling laws carry the powers of E*/E+ of eqs (14)-(18)", "[theory][scaling]") {
  const double rho = 0.7;
  const ScalingLaws base = scaling_laws(rho, 1.5), hot = scaling_laws(rho, 6.0);  // ratio 4
  CHECK_THAT(hot.p_star, WithinRel(4.0 * base.p_star, 1e-14));
  CHECK_THAT(hot.S_star, WithinRel(4.0 * base.S_star, 1e-14));
  CHECK_THAT(hot.kappa_star, WithinRel(8.0 * base.kappa_star, 1e-14));
  CHECK_THAT(hot.D_star, WithinRel(2.0 * base.D_star, 1e-14));
  CHECK_THAT(hot.eta_star, WithinRel(2.0 * base.eta_star, 1e-14));
}
