#pragma once
// When two spheres of unit diameter, separated by dr and with relative velocity dv, touch.
#include <cmath>
#include <limits>

#include "shaker/vec3.hpp"

namespace shaker {

// Delay until |dr + dv t| = 1 while approaching; infinity if they recede or miss, 0 if they
// already touch (round-off) and approach. c / (-b + sqrt(disc)) avoids cancellation.
inline double pair_contact_delay(const Vec3& dr, const Vec3& dv) {
  const double b = dr.dot(dv);
  if (b >= 0) return std::numeric_limits<double>::infinity();
  const double c = dr.squaredNorm() - 1.0;
  if (c <= 0) return 0.0;
  const double disc = b * b - dv.squaredNorm() * c;
  if (disc <= 0) return std::numeric_limits<double>::infinity();
  return c / (-b + std::sqrt(disc));
}

}  // namespace shaker
