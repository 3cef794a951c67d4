// Carnahan-Starling quantities against values worked out by hand.
#include <cmath>
#include <numbers>

#include <catch2/catch.hpp>

#include "shaker/theory.hpp"

using namespace shaker::theory;
using Catch::Matchers::WithinRel;

namespace {
// Densities whose packing fractions are y = 1/4 and y = 1/2 (rho = 6y/pi).
const double rho_quarter = 1.5 / std::numbers::pi;
const double rho_half = 3.0 / std::numbers::pi;
const double root_pi = std::sqrt(std::numbers::pi);
}  // namespace

TEST_CASE("Carnahan-Starling Z and g(sigma) by hand at y = 1/4 and y = 1/2", "[theory][hard-sphere]") {
  // y = 1/4: (1-y)^3 = 27/64.
  //   Z = (1 + 1/4 + 1/16 - 1/64)/(27/64) = (83/64)(64/27) = 83/27 = 3.074074...
  //   g = (1 - 1/8)/(27/64) = (7/8)(64/27) = 56/27 = 2.074074...
  //   check: Z = 1 + 4 y g = 1 + 56/27 = 83/27.
  CHECK_THAT(packing_fraction(rho_quarter), WithinRel(0.25, 1e-15));
  CHECK_THAT(carnahan_starling_Z(rho_quarter), WithinRel(83.0 / 27.0, 1e-14));
  CHECK_THAT(contact_value(rho_quarter), WithinRel(56.0 / 27.0, 1e-14));
  // y = 1/2: (1-y)^3 = 1/8.
  //   Z = (1 + 1/2 + 1/4 - 1/8) * 8 = (13/8) * 8 = 13;  g = (3/4) * 8 = 6;  1 + 4 (1/2) 6 = 13.
  CHECK_THAT(carnahan_starling_Z(rho_half), WithinRel(13.0, 1e-14));
  CHECK_THAT(contact_value(rho_half), WithinRel(6.0, 1e-14));
  // Low-density virial expansion: Z = 1 + 4y + 10y^2 + ..., g = 1 + 5y/2 + ...
  const double y = 1e-4, rho = 6.0 * y / std::numbers::pi;
  CHECK_THAT((carnahan_starling_Z(rho) - 1.0 - 4.0 * y) / (y * y), WithinRel(10.0, 1e-3));
  CHECK_THAT((contact_value(rho) - 1.0) / y, WithinRel(2.5, 1e-3));
}

TEST_CASE("Collision frequencies Phi_P and Phi_W by hand", "[theory][hard-sphere]") {
  // y = 1/4: Phi_P = 3 (56/27)/sqrt(pi) = (56/9)/1.7724538509 = 3.510513...
  //          Phi_W = rho Z/(2 sqrt pi) = (3/(2 pi))(83/27)/(2 sqrt pi) = 83/(36 pi^1.5) = 0.414048...
  CHECK_THAT(phi_P(rho_quarter), WithinRel((56.0 / 9.0) / root_pi, 1e-14));
  CHECK_THAT(phi_P(rho_quarter), WithinRel(3.510513, 1e-6));
  CHECK_THAT(phi_W(rho_quarter), WithinRel(83.0 / (36.0 * std::pow(std::numbers::pi, 1.5)), 1e-14));
  CHECK_THAT(phi_W(rho_quarter), WithinRel(0.4140481, 1e-6));
  // y = 1/2: Phi_P = 3 * 12/sqrt(pi) = 20.3113...;  Phi_W = (3/pi) 13/(2 sqrt pi) = 39/(2 pi^1.5) = 39/11.136656 = 3.501949...
  CHECK_THAT(phi_P(rho_half), WithinRel(36.0 / root_pi, 1e-14));
  CHECK_THAT(phi_W(rho_half), WithinRel(39.0 / (2.0 * std::pow(std::numbers::pi, 1.5)), 1e-14));
  CHECK_THAT(phi_W(rho_half), WithinRel(3.501949, 1e-6));
  // Phi_P keeps full relative accuracy in the dilute limit: 3 (4y)/sqrt(pi) at y -> 0.
  const double y = 1e-12;
  CHECK_THAT(phi_P(6.0 * y / std::numbers::pi), WithinRel(12.0 * y / root_pi, 1e-11));
}

TEST_CASE("Hard-sphere pressure and entropy: hand values and thermodynamic consistency", "[theory][hard-sphere]") {
  // p+ = rho Z: at y = 1/4, (3/(2 pi))(83/27) = 83/(18 pi).
  CHECK_THAT(pressure_dagger(rho_quarter), WithinRel(83.0 / (18.0 * std::numbers::pi), 1e-14));
  // S_ex = -y(4 - 3y)/(1 - y)^2: y = 1/4 -> -(1/4)(13/4)/(9/16) = -13/9; y = 1/2 -> -(1/2)(5/2)/(1/4) = -5.
  CHECK_THAT(cs_excess_entropy(rho_quarter), WithinRel(-13.0 / 9.0, 1e-14));
  CHECK_THAT(cs_excess_entropy(rho_half), WithinRel(-5.0, 1e-14));
  // Ideal part by the documented convention, 5/2 - ln rho.
  CHECK_THAT(entropy_dagger(rho_half), WithinRel(2.5 - std::log(rho_half) - 5.0, 1e-14));
  // The excess entropy must follow from the equation of state it claims to come from:
  // S_ex(y) = -integral_0^y (Z - 1)/y' dy' (Simpson's rule, 2000 intervals).
  for (const double y_max : {0.25, 0.5}) {
    const int intervals = 2000;
    const double h = y_max / intervals;
    double sum = 0.0;
    for (int i = 0; i <= intervals; ++i) {
      const double y = i * h;
      const double integrand = (y == 0.0) ? 4.0 : (carnahan_starling_Z(6.0 * y / std::numbers::pi) - 1.0) / y;
      sum += integrand * ((i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    CHECK_THAT(cs_excess_entropy(6.0 * y_max / std::numbers::pi), WithinRel(-sum * h / 3.0, 1e-10));
  }
}
