#pragma once
/// Basic numeric types shared by every module.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace reachcast {

using Index = Eigen::Index;
using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Quaternion = Eigen::Quaterniond;

/// Number of planned degrees of freedom of the human model (pelvis 6, torso 3, shoulder 3 + 3,
/// upper-arm length, elbow 3, forearm length, wrist 3).
inline constexpr int kNumDof = 23;

using Configuration = Eigen::Matrix<double, kNumDof, 1>;

}  // namespace reachcast
