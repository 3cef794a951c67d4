#include "pictures/colour_range.hpp"

#include "shaker/render_plugin.hpp"

namespace shaker {

double first_frame_colour_top(const std::vector<Vec3>& velocity, double frame_vx, const std::vector<float>& masses) {
  std::vector<float> energies(velocity.size());
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    const Vec3& u = velocity[i];
    const double ux = u.x() - frame_vx;
    const double m = masses.empty() ? 1.0 : masses[i];
    energies[i] = static_cast<float>(0.5 * m * (ux * ux + u.y() * u.y() + u.z() * u.z()));
  }
  return energy_range_top(energies);
}

}  // namespace shaker
