// Small vector types of the DEM engine (Eigen's fixed-size ones), in SI units, and a byte count of arrays.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pavetwin::dem {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Mat3 = Eigen::Matrix3d;

// Bytes a vector holds (its capacity), for the engine's memory accounts.
template <typename T, typename A>
std::size_t held_bytes(const std::vector<T, A>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace pavetwin::dem
