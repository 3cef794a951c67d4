#pragma once
#include <Eigen/Core>

namespace shaker {
using Vec3 = Eigen::Vector3d;
}
