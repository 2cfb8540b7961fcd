#include "reachcast/model/kinematics.hpp"

#include <cmath>

#include "detail/fast_sincos.hpp"

namespace reachcast {
namespace {

template <int A, int B>
inline void mix_columns(Matrix3& r, double s, double c) {
  const Vector3 ca = r.col(A), cb = r.col(B);
  r.col(A) = c * ca + s * cb;
  r.col(B) = c * cb - s * ca;
}

// R ← R · Rot_axis(angle) for a principal axis, by mixing two columns (no full 3×3 product).
// The column indices are compile-time constants per axis, so the columns stay in registers.
inline void rotate_about_axis(Matrix3& r, int axis, double angle) {
  double s, c;
  detail::fast_sincos(angle, &s, &c);
  switch (axis) {  // x: (y, z); y: (z, x); z: (x, y)
    case 0:
      mix_columns<1, 2>(r, s, c);
      break;
    case 1:
      mix_columns<2, 0>(r, s, c);
      break;
    default:
      mix_columns<0, 1>(r, s, c);
      break;
  }
}

}  // namespace

Quaternion KinematicsData::palm_orientation() const {
  Quaternion q(hand_rotation);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

void forward_kinematics(const HumanModel& model, const Configuration& q, KinematicsData* data) {
  Matrix3 r = Matrix3::Identity();
  Vector3 p = Vector3::Zero();
  const auto& joints = model.joints();
  for (int i = 0; i < kNumDof; ++i) {
    const Joint& j = joints[i];
    p.noalias() += r * j.origin_translation;
    if (j.origin_has_rotation) r = r * j.origin_rotation;
    data->joint_position[i] = p;
    data->joint_rotation[i] = r;
    if (j.type == JointType::prismatic) {
      p += (j.axis_sign * q[i]) * r.col(j.axis_index);
    } else {
      rotate_about_axis(r, j.axis_index, j.axis_sign * q[i]);
    }
    if (i == dof::kTorsoY) data->torso_rotation = r;
  }
  data->hand_rotation = r;
  auto& pts = data->points;
  pts[int(Point::pelvis)] = data->joint_position[dof::kPelvisRotZ];
  pts[int(Point::torso)] = data->joint_position[dof::kTorsoX];
  pts[int(Point::shoulder)] = data->joint_position[dof::kShoulderY1];
  pts[int(Point::elbow)] = data->joint_position[dof::kElbowZ];
  pts[int(Point::wrist)] = data->joint_position[dof::kWristZ];
  pts[int(Point::palm)] = p + r * model.palm_offset();
}

Vector3 palm_point(const HumanModel& model, const Configuration& q) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  return fk.point(Point::palm);
}

void palm_jacobian(const HumanModel& model,
                   const KinematicsData& data,
                   Eigen::Matrix<double, 3, kNumDof>* jacobian) {
  const Vector3& palm = data.point(Point::palm);
  const auto& joints = model.joints();
  for (int i = 0; i < kNumDof; ++i) {
    const Joint& j = joints[i];
    const Vector3 axis = j.axis_sign * data.joint_rotation[i].col(j.axis_index);
    if (j.type == JointType::prismatic) {
      jacobian->col(i) = axis;
    } else {
      jacobian->col(i) = axis.cross(palm - data.joint_position[i]);
    }
  }
}

void forward_kinematics_batch(const HumanModel& model,
                              const Eigen::Ref<const Matrix>& positions,
                              Matrix* points,
                              Matrix* palm_orientations) {
  const Index n = positions.cols();
  points->resize(3 * kNumPoints, n);
  if (palm_orientations) palm_orientations->resize(4, n);
  KinematicsData data;
  for (Index i = 0; i < n; ++i) {
    forward_kinematics(model, positions.col(i), &data);
    for (int k = 0; k < kNumPoints; ++k) points->block<3, 1>(3 * k, i) = data.points[k];
    if (palm_orientations) {
      const Quaternion qt = data.palm_orientation();
      palm_orientations->col(i) << qt.w(), qt.x(), qt.y(), qt.z();
    }
  }
}

}  // namespace reachcast
