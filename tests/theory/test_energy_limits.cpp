// Limits with closed forms: the balance model's dilute small-V limit, and the eps -> 1 divergence.
#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "shaker/theory.hpp"

using namespace shaker::theory;
using Catch::Matchers::WithinRel;

TEST_CASE("Balance model: dilute small-V limit in closed form", "[theory][limits]") {
  // Small V/s: erf(a/sqrt2) = sqrt(2/pi)(a - a^3/6 + ...), so the wall factor is
  //   (V^2 + s^2) erf(V/(s sqrt2)) + V s sqrt(2/pi) e^{-V^2/2s^2} = sqrt(2/pi)(2 V s + V^3/(3 s) + ...).
  // Dilute: Z -> 1 and Z - 1 -> 4y = 2 pi rho/3. The balance then reads
  //   (2 V / L) 2 sqrt(2/pi) V s = 3 (2 pi rho/3)(1 - eps^2) s^3 / sqrt(pi)
  //   =>  s^2 = kT/m = 2 sqrt(2) V^2 / (pi rho L (1 - eps^2)),  E = 3 s^2 / 2,
  // with relative corrections of order V^2/(6 s^2) (wall factor) and a few y (Z).
  const long n = 500;
  double previous_error = INFINITY;
  for (const double rho : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    for (const double eps : {0.99, 0.999}) {
      const Solution exact = solve_energy(Model::Balance, rho, eps, 1.0, n);
      REQUIRE(exact.found);
      const double closed = balance_dilute_small_V_kT(rho, eps, 1.0, n);
      // Same arithmetic without the library: V = 4, L = (n/rho)^(1/3).
      const double by_hand = 2.0 * std::sqrt(2.0) * 16.0 / (std::numbers::pi * rho * std::cbrt(n / rho) * (1.0 - eps * eps));
      CHECK_THAT(closed, WithinRel(by_hand, 1e-12));
      const double y = packing_fraction(rho);
      const double expected_size = 16.0 / (6.0 * closed) + 5.0 * y;
      const double error = std::abs(exact.T_star / closed - 1.0);
      INFO("rho = " << rho << ", eps = " << eps << ": T* = " << exact.T_star << ", closed form " << closed);
      CHECK(error < 2.0 * expected_size);
      if (eps == 0.99) {
        CHECK(error < previous_error);  // converges as rho -> 0
        previous_error = error;
      }
    }
  }
  CHECK(previous_error < 1e-4);
  // The same limit with the exact Z (small V only) is the better approximation at finite rho.
  const double rho = 1e-2, eps = 0.999;
  const double exact = solve_energy(Model::Balance, rho, eps, 1.0, n).T_star;
  CHECK(std::abs(balance_small_V_kT(rho, eps, 1.0, n) / exact - 1.0) <
        std::abs(balance_dilute_small_V_kT(rho, eps, 1.0, n) / exact - 1.0));
}

TEST_CASE("E grows monotonically as eps -> 1 and diverges at eps = 1", "[theory][limits]") {
  std::vector<double> restitutions;
  for (int i = 0; i <= 99; ++i) restitutions.push_back(i / 100.0);
  for (int k = 3; k <= 12; ++k) restitutions.push_back(1.0 - std::pow(10.0, -k));
  for (const double rho : {0.01, 0.5, 0.95})
    for (const Model model : {Model::Paper, Model::Balance}) {
      INFO(model_name(model) << ", rho = " << rho);
      double previous = 0.0;
      for (const double eps : restitutions) {
        const Solution solution = solve_energy(model, rho, eps, 1.0, 500);
        REQUIRE(solution.found);
        CHECK(solution.E_star > previous);
        previous = solution.E_star;
      }
      CHECK(previous > 1e10);  // at eps = 1 - 1e-12
      CHECK_FALSE(solve_energy(model, rho, 1.0, 1.0, 500).found);
    }
}

TEST_CASE("E (1 - eps^2) tends to its closed-form limit as eps -> 1", "[theory][limits]") {
  // Paper: as E -> infinity the braces of eq (11) tend to 4 v_w^2, so
  //   (rho Z/(2 sqrt pi)) 4 v_w^2 = 3 (Z - 1)(1 - eps^2) E/sqrt(pi)  =>  E (1 - eps^2) -> 2 rho Z v_w^2/(3 (Z - 1)).
  // Balance: s -> infinity is the small-V limit, E (1 - eps^2) -> (3/2) 4 sqrt2 V^2 Z/(3 L (Z - 1)).
  // By hand at y = 1/2 (Z = 13), v_w = 4: paper limit = 2 (3/pi) 13 * 16 / 36 = 1248/(36 pi) = 11.0347...
  const double rho = 3.0 / std::numbers::pi;
  CHECK_THAT(paper_elastic_limit_E_times_one_minus_eps2(rho, 1.0), WithinRel(1248.0 / (36.0 * std::numbers::pi), 1e-13));
  for (const double rho_test : {0.05, rho}) {
    // The braces approach 4 v_w^2 only as 4 - 2u/sqrt(pi) with u = v_w/sqrt(2E), so the paper needs
    // E ~ 1e13 (u ~ 1e-6) for a 1e-6 comparison.
    const double eps = 1.0 - 1e-12, one_minus_eps2 = (1.0 - eps) * (1.0 + eps);
    const double paper = solve_energy(Model::Paper, rho_test, eps, 1.0, 500).E_star * one_minus_eps2;
    CHECK_THAT(paper, WithinRel(paper_elastic_limit_E_times_one_minus_eps2(rho_test, 1.0), 1e-6));
    const double balance = solve_energy(Model::Balance, rho_test, eps, 1.0, 500).E_star * one_minus_eps2;
    CHECK_THAT(balance, WithinRel(1.5 * balance_small_V_kT(rho_test, eps, 1.0, 500) * one_minus_eps2, 1e-6));
  }
}
