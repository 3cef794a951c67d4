#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace shaker {
using Vec3 = Eigen::Vector3d;
}
