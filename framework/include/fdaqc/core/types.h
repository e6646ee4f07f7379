#pragma once
// Basic numeric types. Coordinates are double, right-handed, x right, y up (docs/method.md §1).
#include <Eigen/Core>
#include <complex>

namespace fdaqc {

using Vec2 = Eigen::Vector2d;
/// A list of planar points, one per row (#P by 2).
using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2>;
using Complex = std::complex<double>;

}  // namespace fdaqc
