// Small vector types of the DEM engine (Eigen's fixed-size ones), in SI units.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pavetwin::dem {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

}  // namespace pavetwin::dem
