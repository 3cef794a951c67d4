// Equilibrium hard-sphere fluid from the Carnahan-Starling equation of state (hard-sphere units).
#include <cmath>
#include <numbers>

#include "shaker/theory.hpp"

namespace shaker::theory {

double packing_fraction(double rho) { return std::numbers::pi * rho / 6.0; }

double carnahan_starling_Z(double rho) {
  const double y = packing_fraction(rho);
  const double one_minus_y = 1.0 - y;
  return (1.0 + y + y * y - y * y * y) / (one_minus_y * one_minus_y * one_minus_y);
}

double contact_value(double rho) {
  const double y = packing_fraction(rho);
  const double one_minus_y = 1.0 - y;
  return (1.0 - 0.5 * y) / (one_minus_y * one_minus_y * one_minus_y);
}

// Z - 1 computed directly, (4y - 2y^2)/(1-y)^3, so it keeps its relative accuracy as rho -> 0
// where Z - 1 would lose digits to cancellation.
static double cs_Z_minus_one(double rho) {
  const double y = packing_fraction(rho);
  const double one_minus_y = 1.0 - y;
  return (4.0 * y - 2.0 * y * y) / (one_minus_y * one_minus_y * one_minus_y);
}

double phi_P(double rho) { return 3.0 * cs_Z_minus_one(rho) / std::sqrt(std::numbers::pi); }

double phi_W(double rho) { return rho * carnahan_starling_Z(rho) / (2.0 * std::sqrt(std::numbers::pi)); }

double pressure_dagger(double rho) { return rho * carnahan_starling_Z(rho); }

double ideal_gas_entropy_dagger(double rho) { return 2.5 - std::log(rho); }

double cs_excess_entropy(double rho) {
  const double y = packing_fraction(rho);
  const double one_minus_y = 1.0 - y;
  return -y * (4.0 - 3.0 * y) / (one_minus_y * one_minus_y);
}

double entropy_dagger(double rho) { return ideal_gas_entropy_dagger(rho) + cs_excess_entropy(rho); }

}  // namespace shaker::theory
