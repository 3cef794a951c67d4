// Both energy balances: equation (11) as typed from the paper, the balance model's wall input
// against direct quadrature, residuals at the returned roots, uniqueness, and clean refusals.
#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "shaker/theory.hpp"

using namespace shaker::theory;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

namespace {
const std::vector<double> densities = {1e-4, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.2, 1.8};
const std::vector<double> restitutions = {0.0, 0.3, 0.9, 0.99, 1.0 - 1e-9};
const std::vector<double> amplitudes = {0.01, 1.0, 100.0};
const std::vector<long> sizes = {1, 100, 500, 1'000'000};
}  // namespace

TEST_CASE("paper_rates is equation (11) as printed", "[theory][balance]") {
  // Typed again from the paper, m = 1: LHS = (rho Z/(2 sqrt pi)) {2 v_w [1 - e^{-v_w^2/(2E)}]
  // (2E/pi)^{1/2} + 4 v_w^2 [1 - erf(v_w (1/(2E))^{1/2})/2]}, RHS = 3 (Z - 1)(1 - eps^2) E / sqrt(pi).
  const double rho = 0.37, eps = 0.8, v_w = 4.0 * 0.7, E = 5.3;
  const double Z = carnahan_starling_Z(rho), pi = std::numbers::pi;
  const double lhs = rho * Z / (2.0 * std::sqrt(pi)) *
                     (2.0 * v_w * (1.0 - std::exp(-v_w * v_w / (2.0 * E))) * std::sqrt(2.0 * E / pi) +
                      4.0 * v_w * v_w * (1.0 - 0.5 * std::erf(v_w * std::sqrt(1.0 / (2.0 * E)))));
  const double rhs = 3.0 * (Z - 1.0) * (1.0 - eps * eps) * E / std::sqrt(pi);
  const EnergyRates rates = paper_rates(rho, eps, v_w, E);
  CHECK_THAT(rates.gain, WithinRel(lhs, 1e-13));
  CHECK_THAT(rates.loss, WithinRel(rhs, 1e-13));
}

TEST_CASE("Balance model wall input equals the flux-weighted Maxwellian integral", "[theory][balance]") {
  // Net power per unit wall area per unit contact density, from its definition: on-coming wall,
  // impacts at rate (u + V) for u > -V gaining 2V(u + V) each; off-going wall, rate (u - V) for
  // u > V losing 2V(u - V) each; u ~ Normal(0, s^2). Midpoint rule on [-12 s, 12 s + V].
  for (const auto& [V, s] : std::vector<std::pair<double, double>>{{4.0, 0.3}, {4.0, 4.0}, {0.04, 3.0}}) {
    const int cells = 400'000;
    const double lo = -V - 12.0 * s, hi = V + 12.0 * s, du = (hi - lo) / cells;
    double power = 0.0;
    for (int i = 0; i < cells; ++i) {
      const double u = lo + (i + 0.5) * du;
      const double density = std::exp(-0.5 * u * u / (s * s)) / (s * std::sqrt(2.0 * std::numbers::pi));
      if (u > -V) power += 2.0 * V * (u + V) * (u + V) * density * du;
      if (u > V) power -= 2.0 * V * (u - V) * (u - V) * density * du;
    }
    CHECK_THAT(2.0 * V * wall_gain_factor(V, s), WithinRel(power, 1e-7));
  }
  // Per sphere: two walls of area L^2 at contact density rho Z, divided by N = rho L^3.
  const double rho = 0.4, L = box_side(rho, 500), s = 2.0, V = 4.0;
  CHECK_THAT(balance_rates(rho, 0.9, V, L, s).gain,
             WithinRel(L * L * rho * carnahan_starling_Z(rho) * 2.0 * V * wall_gain_factor(V, s) / 500.0, 1e-13));
}

TEST_CASE("Residual at the root is below 1e-10 relative, both models", "[theory][balance]") {
  int solved = 0;
  for (const double rho : densities)
    for (const double eps : restitutions)
      for (const double lambda : amplitudes) {
        const Solution paper = solve_energy(Model::Paper, rho, eps, lambda, 0);
        REQUIRE(paper.found);
        CHECK(paper.E_star == paper.T_star);
        CHECK(paper_rates(rho, eps, 4.0 * lambda, paper.E_star).relative_residual() < 1e-10);
        ++solved;
        for (const long n : sizes) {
          const Solution balance = solve_energy(Model::Balance, rho, eps, lambda, n);
          REQUIRE(balance.found);
          CHECK_THAT(balance.E_star, WithinRel(1.5 * balance.T_star, 1e-15));
          const double s = std::sqrt(balance.T_star);
          CHECK(balance_rates(rho, eps, 4.0 * lambda, box_side(rho, n), s).relative_residual() < 1e-10);
          CHECK(balance.relative_residual < 1e-10);
          ++solved;
        }
      }
  CHECK(solved == 750);
}

TEST_CASE("The root is unique: one sign change of gain - loss over 24 decades", "[theory][balance]") {
  for (const double rho : {0.01, 0.5, 0.99})
    for (const double eps : {0.0, 0.9, 0.999}) {
      int paper_changes = 0, balance_changes = 0;
      double paper_before = NaN, balance_before = NaN;
      const double L = box_side(rho, 500);
      for (double log_x = -12.0; log_x <= 12.0; log_x += 0.01) {
        const double x = std::pow(10.0, log_x);
        const EnergyRates paper = paper_rates(rho, eps, 4.0, x);
        const EnergyRates balance = balance_rates(rho, eps, 4.0, L, std::sqrt(x));
        const double paper_now = paper.gain - paper.loss, balance_now = balance.gain - balance.loss;
        if (!std::isnan(paper_before) && (paper_before > 0) != (paper_now > 0)) ++paper_changes;
        if (!std::isnan(balance_before) && (balance_before > 0) != (balance_now > 0)) ++balance_changes;
        paper_before = paper_now;
        balance_before = balance_now;
      }
      INFO("rho = " << rho << ", eps = " << eps);
      CHECK(paper_changes == 1);
      CHECK(balance_changes == 1);
    }
}

TEST_CASE("No steady state and bad input are reported cleanly", "[theory][balance]") {
  for (const Model model : {Model::Paper, Model::Balance}) {
    const auto no_root = [&](double rho, double eps, double lambda, long n, const char* why) {
      const Solution solution = solve_energy(model, rho, eps, lambda, n);
      INFO(model_name(model) << ": rho = " << rho << ", eps = " << eps << ", lambda = " << lambda);
      CHECK_FALSE(solution.found);
      CHECK(std::isnan(solution.E_star));
      CHECK(std::isnan(solution.T_star));
      CHECK_THAT(solution.message, Contains(why));
    };
    no_root(0.5, 1.0, 1.0, 500, "eps = 1");
    no_root(0.0, 0.9, 1.0, 500, "no gas");
    no_root(-0.1, 0.9, 1.0, 500, "no gas");
    no_root(2.0, 0.9, 1.0, 500, "Carnahan-Starling diverges");
    no_root(NaN, 0.9, 1.0, 500, "finite");
    no_root(0.5, NaN, 1.0, 500, "finite");
    no_root(0.5, 0.9, INFINITY, 500, "finite");
    no_root(0.5, 1.5, 1.0, 500, "[0, 1]");
    no_root(0.5, -0.1, 1.0, 500, "[0, 1]");
    no_root(0.5, 0.9, 0.0, 500, "unshaken");
  }
  const Solution no_spheres = solve_energy(Model::Balance, 0.5, 0.9, 1.0, 0);
  CHECK_FALSE(no_spheres.found);
  CHECK_THAT(no_spheres.message, Contains("N = 0"));
  CHECK(solve_energy(Model::Paper, 0.5, 0.9, 1.0, 0).found);  // eq (11) has no N
}

TEST_CASE("E* scales exactly as v_w^2 in both models", "[theory][balance]") {
  // Eq (11) depends on E only through v_w^2/E and is homogeneous of degree 2 in v_w; the balance
  // model's gain and loss are both homogeneous of degree 3 in (V, s). So E*/lambda^2 is fixed.
  for (const Model model : {Model::Paper, Model::Balance}) {
    const double reference = solve_energy(model, 0.6, 0.9, 1.0, 500).E_star;
    for (const double lambda : {0.01, 0.25, 3.0, 100.0})
      CHECK_THAT(solve_energy(model, 0.6, 0.9, lambda, 500).E_star / (lambda * lambda), WithinRel(reference, 1e-11));
  }
}

TEST_CASE("Balance model depends on N through the box side, the paper's does not", "[theory][balance]") {
  // Wall input per sphere falls as 1/L, so a bigger box is colder.
  const double small = solve_energy(Model::Balance, 0.5, 0.9, 1.0, 100).E_star;
  const double large = solve_energy(Model::Balance, 0.5, 0.9, 1.0, 500).E_star;
  CHECK(small > large);
  CHECK(solve_energy(Model::Paper, 0.5, 0.9, 1.0, 100).E_star == solve_energy(Model::Paper, 0.5, 0.9, 1.0, 500).E_star);
}
