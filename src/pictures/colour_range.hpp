#pragma once
// The colour range of a run's pictures, one for the whole run: zero to the 99th percentile of
// the spheres' kinetic energies in its first frame (energy_range_top), fixed before the first
// frame is drawn so that a resumed run keeps it.
#include <vector>

#include "shaker/vec3.hpp"

namespace shaker {

// What the colour bar says of such a range.
inline constexpr const char* kFirstFrameColourNote = "99th percentile\nof its first frame";

// The top of the range for spheres with these velocities and masses (empty: all 1), their
// energies 1/2 m v^2 taken relative to a frame moving at frame_vx along x (0: the lab; the box's
// velocity: the box frame), as the render plugin computes them.
double first_frame_colour_top(const std::vector<Vec3>& velocity, double frame_vx, const std::vector<float>& masses);

}  // namespace shaker
