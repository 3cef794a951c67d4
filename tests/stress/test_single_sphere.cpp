// One sphere in the saw-tooth shaker (docs/stress.md, "A single sphere"): the one-dimensional
// theory of Warr and Huntley gives E_xx = (1 + 3 eps_w) V^2 / (4 (1 - eps_w)), V = 4 lambda
// omega, when every wall impact comes at a random phase. The exact dynamics lock phases, so the
// energy of one box differs from it; an independent exact 1-D integrator shows the engine gets
// those differences right, and the average over box sizes is compared with the theory.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "stress.hpp"

using namespace shaker;
using namespace shaker::test;
using namespace shaker::stress;

namespace {

constexpr double kLambda = 0.01, kEpsW = 0.99, kV = 4 * kLambda;
constexpr double kTheory = (1 + 3 * kEpsW) / (4 * (1 - kEpsW)) * kV * kV;  // Warr-Huntley, random phases

// The x motion alone, in the box frame: walls at rest at 0 and ell (the centre's range), the
// frame's velocity -W jumping by 2V at the turning points (W = +V on [-1/4, 1/4), -V on
// [1/4, 3/4)), so u = v - W gains 2V at t = 1/4 and loses it at 3/4. Wall hits: u -> -eps_w u.
class Exact1D {
 public:
  Exact1D(double ell, double x0, double u0) : ell_(ell), x_(x0), u_(u0) {}
  void advance_to(double t_end) {
    while (t_ < t_end) {
      const double t_wall = u_ > 0 ? t_ + (ell_ - x_) / u_ : u_ < 0 ? t_ - x_ / u_ : kInf;
      const double t = std::min({t_wall, next_kick_, t_end});
      x_ += u_ * (t - t_);
      t_ = t;
      if (t == next_kick_) {
        u_ += W_ > 0 ? 2 * kV : -2 * kV;
        W_ = -W_;
        next_kick_ += 0.5;
      } else if (t == t_wall) {
        x_ = u_ > 0 ? ell_ : 0.0;
        u_ = -kEpsW * u_;
      }
    }
  }
  double lab_energy() const { return 0.5 * (u_ + W_) * (u_ + W_); }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double ell_, x_, u_, t_ = 0, W_ = kV, next_kick_ = 0.25;
};

// Free flight between the walls, ell = L - sigma, and its box: N = 1 at rho = 1 / L^3.
std::vector<std::string> single_sphere(double ell) {
  char rho[64];
  std::snprintf(rho, sizeof rho, "system.rho=%.17g", 1.0 / std::pow(ell + 1.0, 3));
  return {rho, "shaker.lambda=" + std::to_string(kLambda), "system.eps_w=" + std::to_string(kEpsW),
          "initial.components=[\"x\"]", "initial.energy=" + std::to_string(kTheory)};
}

// Samples every `dt` cycles after `skip`, in blocks of `block` cycles: the time average of E_xx
// (lab) with its blocking error. E_xx changes only at wall hits, tens of cycles apart here.
template <class Advance>
Estimate1 time_average(Advance&& energy_at, double skip, double cycles, double dt, double block) {
  std::vector<double> blocks;
  double sum = 0;
  long n = 0;
  for (double t = skip + dt, next = skip + block; t <= skip + cycles; t += dt) {
    sum += energy_at(t);
    ++n;
    if (t >= next) {
      blocks.push_back(sum / n);
      sum = 0;
      n = 0;
      next += block;
    }
  }
  return blocked(blocks);
}

// E_xx of one sphere in the engine, with the engine's own overlap-and-escape check on.
Estimate1 engine_energy(double ell, double cycles, double relax, long seed = 1) {
  auto sets = single_sphere(ell);
  sets.push_back("debug.check_overlaps=true");
  sets.push_back("schedule.seed=" + std::to_string(seed));
  auto sim = simulation_from("[system]\nN = 1\n", sets);
  return time_average([&](double t) { sim->run_until(t); return sim->energies().lab.x(); },
                      5 * relax, cycles, 10.0, relax);
}

// Energy relaxation time in cycles: 1/(2(1 - eps_w)) hits, each a flight ell / v_rms.
double relaxation(double ell) { return ell / std::sqrt(2 * kTheory) / (2 * (1 - kEpsW)); }

}  // namespace

TEST_CASE("one sphere: the engine follows an exact 1-D integrator, also where Warr-Huntley fails", "[stress]") {
  // The same start in both; the x motion has no exponential chaos (the map is a shear plus
  // jumps), so round-off stays small and the two agree sample by sample, not only on average.
  // Which box agrees with the theory depends on the start (docs/stress.md): not checked here.
  for (double ell : {50.0, 80.0, 96.0}) {
    INFO("ell = " << ell);
    const Scene s = scene_from("[system]\nN = 1\n", single_sphere(ell));
    const InitialState start = make_initial_state(s);
    auto sim = make_simulation(s.system_config(), start);
    const double W0 = sim->box().V(0.0);
    REQUIRE(W0 == kV);
    Exact1D ref(ell, start.position[0].x() - 0.5, start.velocity[0].x() - W0);
    double worst = 0, sum_sim = 0, sum_ref = 0;
    for (double t = 10; t <= 1e7; t += 10) {
      sim->run_until(t);
      ref.advance_to(t);
      const double a = sim->energies().lab.x(), b = ref.lab_energy();
      worst = std::max(worst, std::abs(a - b) / b);
      sum_sim += a;
      sum_ref += b;
    }
    INFO("time averages over 10^7 cycles: engine " << sum_sim / 1e6 / kTheory << ", 1-D integrator "
         << sum_ref / 1e6 / kTheory << " of the theory; worst relative difference " << worst);
    CHECK(worst < 1e-9);  // round-off: ~1e-16 a hit, growing at most linearly over ~10^6 hits
  }
}

TEST_CASE("one sphere: Warr-Huntley's E_xx on average over box sizes", "[stress]") {
  // Eleven boxes, ell = 80 ... 160: at every one the free flight is 140-280 cycles, far above the
  // period, and a hit changes it by 20-40 cycles (the random-phase regime of the theory).
  std::vector<double> ratios;
  for (double ell = 80; ell <= 160; ell += 8) {
    const Estimate1 e = engine_energy(ell, 5e7, relaxation(ell));
    ratios.push_back(e.mean / kTheory);
    UNSCOPED_INFO("ell = " << ell << ": E_xx / theory = " << e.mean / kTheory << " +- " << e.error / kTheory);
  }
  // The spread between boxes (phase locking) is far larger than each run's error; the standard
  // error of the mean over boxes is the sample deviation over sqrt(n), which contains both.
  double mean = 0, var = 0;
  for (double r : ratios) mean += r;
  mean /= ratios.size();
  for (double r : ratios) var += (r - mean) * (r - mean);
  const double se = std::sqrt(var / (ratios.size() - 1) / ratios.size());
  INFO("mean over " << ratios.size() << " boxes: " << mean << " +- " << se << " (theory 1)");
  CHECK(std::abs(mean - 1.0) < 3 * se);
  CHECK(se < 0.05);  // the comparison means something only if the mean is this well known
}
