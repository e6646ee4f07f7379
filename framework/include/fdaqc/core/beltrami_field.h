#pragma once
// A Beltrami coefficient μ per face of a mesh (piecewise constant on P1 triangles).
#include <Eigen/Core>

namespace fdaqc {

/// #F complex values, μ(T) = f_z̄ / f_z on face T.
using BeltramiField = Eigen::VectorXcd;

}  // namespace fdaqc
