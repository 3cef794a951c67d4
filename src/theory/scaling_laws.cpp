// Corresponding-states scaling laws (13)-(18) of the paper, implemented as printed.
// E*/E+ with E+ = 3/2 is kT in saw-tooth units when E* is a kinetic energy per sphere.
#include <cmath>

#include "shaker/theory.hpp"

namespace shaker::theory {

ScalingLaws scaling_laws(double rho, double E_star) {
  const double ratio = E_star / E_dagger;
  const Transport hs = enskog(rho);
  return ScalingLaws{
      .p_star = pressure_dagger(rho) * ratio,
      .S_star = entropy_dagger(rho) * ratio,
      .kappa_star = hs.kappa * std::pow(ratio, 1.5),
      .D_star = hs.D * std::sqrt(ratio),
      .eta_star = hs.eta * std::sqrt(ratio),
  };
}

}  // namespace shaker::theory
