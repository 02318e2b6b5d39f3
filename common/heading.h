// The heading of a rotation: the angle about the vertical (z) of its x axis, the body's forward
// axis, projected on the horizontal plane (rad, in (-pi, pi]).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace glio {

inline double HeadingRad(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace glio
