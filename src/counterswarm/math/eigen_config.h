// Eigen fields in config structs: the config visitors (common/config.h) know std::array,
// so Vector3d fields are visited through one.
#pragma once

#include <array>
#include <string_view>

#include <Eigen/Core>

namespace counterswarm::math {

/// Visits a Vector3d as the TOML array `key = [x, y, z]`.
template <class V>
void VisitVector3(V& v, std::string_view key, Eigen::Vector3d& x) {
  std::array<double, 3> a = {x.x(), x.y(), x.z()};
  v(key, a);
  x = Eigen::Vector3d(a[0], a[1], a[2]);
}

}  // namespace counterswarm::math
