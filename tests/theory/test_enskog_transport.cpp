// Enskog transport coefficients against hand arithmetic, and their dilute Chapman-Enskog limit.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "shaker/theory.hpp"

using namespace shaker::theory;
using Catch::Matchers::WithinRel;

namespace {
const double root_pi = std::sqrt(std::numbers::pi);
const double eta0 = 5.0 / (16.0 * root_pi);     // 0.17630...
const double kappa0 = 75.0 / (64.0 * root_pi);  // 0.66115...
}  // namespace

TEST_CASE("Dilute Chapman-Enskog coefficients in hard-sphere units", "[theory][enskog]") {
  const Transport dilute = chapman_enskog_dilute(0.3);
  CHECK_THAT(dilute.eta, WithinRel(0.1763093, 1e-6));
  CHECK_THAT(dilute.kappa, WithinRel(0.6611598, 1e-6));
  CHECK_THAT(dilute.D, WithinRel(3.0 / (8.0 * root_pi * 0.3), 1e-14));
  // kappa0 = (15/4)(k/m) eta0 for monatomic hard spheres (Eucken ratio 5/2 * 3/2).
  CHECK_THAT(dilute.kappa, WithinRel(3.75 * dilute.eta, 1e-14));
}

TEST_CASE("Enskog coefficients by hand at y = 1/4 and y = 1/2", "[theory][enskog]") {
  // y = 1/4: b = 4y = 1, g = 56/27 = 2.0740741, 1/g = 27/56 = 0.4821429.
  //   eta/eta0     = 0.4821429 + 0.8 * 1 + 0.761 * 1 * 2.0740741 = 0.4821429 + 0.8 + 1.5783704 = 2.8605132
  //   kappa/kappa0 = 0.4821429 + 1.2 * 1 + 0.755 * 1 * 2.0740741 = 0.4821429 + 1.2 + 1.5659259 = 3.2480688
  //   D/D0         = 0.4821429
  const double rho_quarter = 1.5 / std::numbers::pi;
  const Transport quarter = enskog(rho_quarter);
  CHECK_THAT(quarter.eta / eta0, WithinRel(2.8605132, 1e-7));
  CHECK_THAT(quarter.kappa / kappa0, WithinRel(3.2480688, 1e-7));
  CHECK_THAT(quarter.D / chapman_enskog_dilute(rho_quarter).D, WithinRel(27.0 / 56.0, 1e-14));
  // y = 1/2: b = 2, g = 6.
  //   eta/eta0     = 1/6 + 0.8 * 2 + 0.761 * 4 * 6 = 0.1666667 + 1.6 + 18.264 = 20.0306667
  //   kappa/kappa0 = 1/6 + 1.2 * 2 + 0.755 * 4 * 6 = 0.1666667 + 2.4 + 18.12  = 20.6866667
  //   D/D0         = 1/6;  D0 = 3/(8 sqrt(pi) * 3/pi) = sqrt(pi)/8 = 0.2215567, so D = 0.0369261
  const Transport half = enskog(3.0 / std::numbers::pi);
  CHECK_THAT(half.eta / eta0, WithinRel(20.0306667, 1e-7));
  CHECK_THAT(half.kappa / kappa0, WithinRel(20.6866667, 1e-7));
  CHECK_THAT(half.D, WithinRel(0.0369261, 1e-5));
}

TEST_CASE("Enskog reduces to the dilute Chapman-Enskog values as rho -> 0", "[theory][enskog]") {
  for (const double rho : {1e-3, 1e-5, 1e-8}) {
    const Transport dense = enskog(rho), dilute = chapman_enskog_dilute(rho);
    const double y = packing_fraction(rho);
    // 1/g = 1 - 5y/2 + 7y^2/4, so eta/eta0 = 1 + 0.7 y + 13.9 y^2 and kappa/kappa0 = 1 + 2.3 y + 13.8 y^2:
    // the first-order slopes 0.7 and 2.3 must appear with a relative error below 40 y.
    CHECK_THAT((dense.eta / dilute.eta - 1.0) / y, WithinRel(0.7, 40.0 * y + 1e-6));
    CHECK_THAT((dense.kappa / dilute.kappa - 1.0) / y, WithinRel(2.3, 40.0 * y + 1e-6));
    CHECK_THAT(dense.D / dilute.D, WithinRel(1.0, 3.0 * y));
  }
  const Transport dense = enskog(1e-12), dilute = chapman_enskog_dilute(1e-12);
  CHECK_THAT(dense.eta, WithinRel(dilute.eta, 1e-11));
  CHECK_THAT(dense.kappa, WithinRel(dilute.kappa, 1e-11));
  CHECK_THAT(dense.D, WithinRel(dilute.D, 1e-11));
}
