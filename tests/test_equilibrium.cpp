// Equilibrium hard spheres (periodic, elastic): pressure from the collision virial against
// the equation of state, Maxwell-Boltzmann velocities; and the homogeneous cooling state.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "helpers.hpp"
#include "shaker/statistics.hpp"
#include "shaker/theory.hpp"

using namespace shaker;
using namespace shaker::test;

namespace {

const char* kPeriodicBox = R"(
  [system]
  N = 2000
  eps = 1.0
  x_boundary = "periodic"
  lateral = "periodic"
  [shaker]
  law = "none"
  [initial]
  energy = 1.5
)";

// Kolafa-Labik-Malijevsky equation of state, accurate to ~1e-4 in the fluid: it measures
// Carnahan-Starling's own error, which the tolerance must include.
double klm_Z(double rho) {
  const double y = M_PI * rho / 6;
  return (1 + y + y * y - 2.0 / 3.0 * (y * y * y + y * y * y * y)) / std::pow(1 - y, 3);
}

}  // namespace

TEST_CASE("collision-virial pressure matches Carnahan-Starling within its statistics", "[physics]") {
  for (double rho : {0.3, 0.6, 0.9}) {
    auto sim = simulation_from(kPeriodicBox, {"system.rho=" + std::to_string(rho)});
    const double N = 2000, T = 1.0;  // E = 3/2 T per sphere, conserved
    // Melt the lattice and equilibrate: 100 collisions per sphere.
    run_collisions(*sim, 100'000, 0.1);
    // 64 blocks of 30'000 collisions: Z from the virial accumulated in each block.
    std::vector<double> Z;
    const double block_time = 30'000.0 / (N / 2 * 4 * rho * theory::contact_value(rho) * std::sqrt(M_PI * T));
    for (int b = 0; b < 64; ++b) {
      const double w0 = sim->accumulators().virial, t0 = sim->time();
      sim->run_until(t0 + block_time);
      Z.push_back(1.0 + (sim->accumulators().virial - w0) / (3.0 * N * T * (sim->time() - t0)));
    }
    const Estimate z = blocked_mean(Z);
    const double cs = theory::carnahan_starling_Z(rho);
    const double tolerance = 3.0 * z.error + std::abs(cs - klm_Z(rho));
    INFO("rho " << rho << ": Z = " << z.mean << " +- " << z.error << ", CS " << cs << ", KLM " << klm_Z(rho));
    CHECK(std::abs(z.mean - cs) < tolerance);
    CHECK(z.error < 0.005 * cs);  // the comparison is a sharp one
  }
}

TEST_CASE("velocity components pass a Kolmogorov-Smirnov test against the Maxwellian", "[physics]") {
  auto sim = simulation_from(kPeriodicBox, {"system.rho=0.3"});
  run_collisions(*sim, 200'000, 0.1);
  std::vector<Vec3> v;
  sim->velocities(v);
  std::vector<double> u;
  for (const Vec3& x : v)
    for (int d = 0; d < 3; ++d) u.push_back(x[d]);
  std::sort(u.begin(), u.end());
  // The exact temperature from the conserved energy (3N - 3 free components).
  const double T = 2.0 * sim->energies().com.sum() * 2000.0 / (3.0 * 2000.0 - 3.0);
  double D = 0;
  const double n = static_cast<double>(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double F = 0.5 * std::erfc(-u[k] / std::sqrt(2 * T));
    D = std::max({D, std::abs(F - k / n), std::abs(F - (k + 1) / n)});
  }
  INFO("KS statistic sqrt(n) D = " << std::sqrt(n) * D);
  CHECK(std::sqrt(n) * D < 1.63);  // 1% critical value of the Kolmogorov distribution
  // And it can fail: the same data against a 30% wrong temperature is rejected.
  double D_wrong = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double F = 0.5 * std::erfc(-u[k] / std::sqrt(2 * 1.3 * T));
    D_wrong = std::max({D_wrong, std::abs(F - k / n), std::abs(F - (k + 1) / n)});
  }
  CHECK(std::sqrt(n) * D_wrong > 1.63);
}

TEST_CASE("homogeneous cooling follows Haff's law with the Enskog collision rate", "[physics]") {
  // dT/dt = -(1 - eps^2)/3 omega_E (1 + 3 a2 / 16) T with omega_E = 4 rho g(sigma) sqrt(pi T):
  // T = T0/(1 + t/t0)^2, t0 = 2 / (A sqrt(T0)), A = (4/3)(1 - eps^2)(1 + 3 a2/16) rho g sqrt(pi).
  // a2 is the first Sonine coefficient of the cooling state (van Noije and Ernst 1998, d = 3),
  // a 0.3% correction at eps = 0.9.
  // Eight independent boxes of 2000 spheres (L = 20, ~30 mean free paths): small enough that
  // the shear instability of the cooling state stays slow over one decade, and together as
  // precise as one box of 16000 (relative fluctuation of T ~ 0.3%).
  const double rho = 0.25, eps = 0.9, T0 = 1.0;
  const double a2 = 16 * (1 - eps) * (1 - 2 * eps * eps) /
                    (9 + 24 * 3 - eps * (41 - 8 * 3) + 30 * eps * eps * (1 - eps));
  const double A = 4.0 / 3.0 * (1 - eps * eps) * (1 + 3 * a2 / 16) * rho * theory::contact_value(rho) * std::sqrt(M_PI);
  const double t0 = 2.0 / (A * std::sqrt(T0));
  const double t_end = t0 * (std::sqrt(10.0) - 1.0);  // one decade of cooling
  const int boxes = 8, points = 20;
  std::vector<double> T(points, 0.0);
  for (int b = 0; b < boxes; ++b) {
    auto sim = simulation_from(R"(
      [system]
      N = 2000
      x_boundary = "periodic"
      lateral = "periodic"
      [shaker]
      law = "none"
      [initial]
      energy = 1.5
    )", {"system.rho=0.25", "system.eps=1", "schedule.seed=" + std::to_string(b + 1)});
    // Start from an equilibrium fluid (the lattice has no pairs at contact, which would slow
    // the first collisions): elastic for 20 collisions per sphere, then switch eps on.
    run_collisions(*sim, 20'000, 0.1);
    Restitution r = sim->config().restitution;
    r.eps = eps;
    sim->set_restitution(r);
    const double t_start = sim->time();
    for (int k = 1; k <= points; ++k) {
      sim->run_until(t_start + t_end * k / points);
      T[k - 1] += 2.0 / 3.0 * sim->energies().com.sum() / boxes;
    }
  }
  double worst = 0;
  for (int k = 1; k <= points; ++k) {
    const double t = t_end * k / points;
    const double haff = T0 / std::pow(1 + t / t0, 2);
    worst = std::max(worst, std::abs(T[k - 1] / haff - 1));
    INFO("t/t0 = " << t / t0 << ": T = " << T[k - 1] << ", Haff " << haff);
    CHECK(T[k - 1] / haff == Approx(1.0).epsilon(0.03));
  }
  CHECK(T.back() < 0.11 * T0);
  WARN("largest relative deviation from Haff's law over the decade: " << worst);
}
