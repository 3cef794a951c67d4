#include "figures.hpp"

namespace shaker::figures {

const std::vector<Figure>& all_figures() {
  static const std::vector<Figure> list = {
      {2, "equilibration time against density for several amplitudes (elastic spheres)", figure2},
      {3, "x-energy percentage against time at lambda = 1 and 100 box lengths", figure3},
      {5, "the six energy components of rough spheres, all energy initially in z", figure5},
      {6, "kinetic theory: E* against density for several eps (both models)", figure6},
      {7, "kinetic theory beside the simulations: E* against density (Table 1 runs 12-21)", figure7},
      {8, "Gamma against amplitude, N = 500, rho = 0.9", figure8},
      {9, "Gamma against box side L for N = 100 and 500", figure9},
      {10, "Gamma against lambda / Lambda, Lambda = rho^(-1/3)", figure10},
      {11, "velocity distributions of runs 26, 16, 20 beside Maxwell-Boltzmann, rms speed against time", figure11},
      {12, "box-frame velocity distribution of run 20 beside Maxwell-Boltzmann", figure12},
  };
  return list;
}

}  // namespace shaker::figures
