#include "reachcast/model/kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "detail/fast_sincos.hpp"
#include "detail/joint_centres_batch.hpp"
#include "reachcast/core/error.hpp"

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

namespace detail {
namespace {

// Configurations per block: the frames of a block, one array per coefficient, fit in L1 and
// the lane loops vectorise.
constexpr int kLanes = 8;

struct Lanes3 {
  double v[3][kLanes];
};

// v ← v + R·t, with the association Eigen's fixed-size product uses (`p.noalias() += r * t`,
// `p + r * t`): the first two rows as (a0 + a1) + a2, the last as a0 + (a1 + a2).
[[gnu::always_inline]] inline void add_rotated(const double (&r)[9][kLanes],
                                               const Vector3& t,
                                               Lanes3& p) {
  for (int k = 0; k < 2; ++k) {
    for (int b = 0; b < kLanes; ++b) {
      p.v[k][b] += (r[k][b] * t[0] + r[3 + k][b] * t[1]) + r[6 + k][b] * t[2];
    }
  }
  for (int b = 0; b < kLanes; ++b) {
    p.v[2][b] += r[2][b] * t[0] + (r[5][b] * t[1] + r[8][b] * t[2]);
  }
}

// R ← R·O with Eigen's association of the 3×3 product (as add_rotated, row by row).
[[gnu::always_inline]] inline void multiply_rotation(double (&r)[9][kLanes], const Matrix3& o) {
  double out[9][kLanes];
  for (int col = 0; col < 3; ++col) {
    for (int k = 0; k < 2; ++k) {
      for (int b = 0; b < kLanes; ++b) {
        out[3 * col + k][b] =
            (r[k][b] * o(0, col) + r[3 + k][b] * o(1, col)) + r[6 + k][b] * o(2, col);
      }
    }
    for (int b = 0; b < kLanes; ++b) {
      out[3 * col + 2][b] = r[2][b] * o(0, col) + (r[5][b] * o(1, col) + r[8][b] * o(2, col));
    }
  }
  for (int e = 0; e < 9; ++e) {
    for (int b = 0; b < kLanes; ++b) r[e][b] = out[e][b];
  }
}

// Columns A, B of R ← c·A + s·B, c·B − s·A (rotate_about_axis, lane by lane).
template <int A, int B>
[[gnu::always_inline]] inline void mix_lanes(double (&r)[9][kLanes],
                                             const double* s,
                                             const double* c) {
  for (int k = 0; k < 3; ++k) {
    for (int b = 0; b < kLanes; ++b) {
      const double ca = r[3 * A + k][b], cb = r[3 * B + k][b];
      r[3 * A + k][b] = c[b] * ca + s[b] * cb;
      r[3 * B + k][b] = c[b] * cb - s[b] * ca;
    }
  }
}

// Joint centres of `count` ≤ kLanes configurations (the missing lanes repeat the last one).
[[gnu::always_inline]] inline void centres_block(const HumanModel& model,
                                                 const double* q,
                                                 Index q_stride,
                                                 int count,
                                                 double* points,
                                                 Index points_stride) {
  double r[9][kLanes];
  Lanes3 p;
  for (int e = 0; e < 9; ++e) {
    for (int b = 0; b < kLanes; ++b) r[e][b] = (e % 4 == 0) ? 1.0 : 0.0;
  }
  for (int k = 0; k < 3; ++k) {
    for (int b = 0; b < kLanes; ++b) p.v[k][b] = 0.0;
  }
  // Where each joint centre is read: the frame of that joint, before its motion.
  Lanes3 centres[kNumPoints - 1];
  const int centre_joint[kNumPoints - 1] = {dof::kPelvisRotZ, dof::kTorsoX, dof::kShoulderY1,
                                            dof::kElbowZ, dof::kWristZ};
  const auto& joints = model.joints();
  double angle[kLanes], s[kLanes], c[kLanes];
  for (int i = 0; i < kNumDof; ++i) {
    const Joint& j = joints[std::size_t(i)];
    // A zero translation adds only zeros (it can at most turn a −0 into +0), so it is skipped.
    if (!j.origin_translation.isZero(0.0)) add_rotated(r, j.origin_translation, p);
    if (j.origin_has_rotation) multiply_rotation(r, j.origin_rotation);
    for (int m = 0; m < kNumPoints - 1; ++m) {
      if (centre_joint[m] == i) centres[m] = p;
    }
    for (int b = 0; b < kLanes; ++b) {
      angle[b] = j.axis_sign * q[std::min(b, count - 1) * q_stride + i];
    }
    if (j.type == JointType::prismatic) {
      const int axis = j.axis_index;
      for (int k = 0; k < 3; ++k) {
        for (int b = 0; b < kLanes; ++b) p.v[k][b] += angle[b] * r[3 * axis + k][b];
      }
      continue;
    }
    fast_sincos_lanes<kLanes>(angle, s, c);
    switch (j.axis_index) {  // x: (y, z); y: (z, x); z: (x, y)
      case 0:
        mix_lanes<1, 2>(r, s, c);
        break;
      case 1:
        mix_lanes<2, 0>(r, s, c);
        break;
      default:
        mix_lanes<0, 1>(r, s, c);
        break;
    }
  }
  add_rotated(r, model.palm_offset(), p);
  for (int b = 0; b < count; ++b) {
    double* out = points + b * points_stride;
    for (int m = 0; m < kNumPoints - 1; ++m) {
      for (int k = 0; k < 3; ++k) out[3 * m + k] = centres[m].v[k][b];
    }
    for (int k = 0; k < 3; ++k) out[3 * (kNumPoints - 1) + k] = p.v[k][b];
  }
}

// The block compiled for baseline x86-64 (2 doubles per vector), AVX (4) and AVX-512 (8)
// (simd.hpp).
void centres_block_baseline(const HumanModel& model,
                            const double* q,
                            Index q_stride,
                            int count,
                            double* points,
                            Index points_stride) {
  centres_block(model, q, q_stride, count, points, points_stride);
}

#ifdef REACHCAST_SIMD_CLONES
__attribute__((target("avx"))) void centres_block_avx(const HumanModel& model,
                                                      const double* q,
                                                      Index q_stride,
                                                      int count,
                                                      double* points,
                                                      Index points_stride) {
  centres_block(model, q, q_stride, count, points, points_stride);
}

__attribute__((target("avx512f"))) void centres_block_avx512(const HumanModel& model,
                                                             const double* q,
                                                             Index q_stride,
                                                             int count,
                                                             double* points,
                                                             Index points_stride) {
  centres_block(model, q, q_stride, count, points, points_stride);
}
#else
constexpr auto centres_block_avx = centres_block_baseline;
constexpr auto centres_block_avx512 = centres_block_baseline;
#endif

using BlockFunction = void (*)(const HumanModel&, const double*, Index, int, double*, Index);

BlockFunction block_function(SimdKernel kernel) {
  return simd_variant<BlockFunction>(kernel, centres_block_baseline, centres_block_avx,
                                     centres_block_avx512);
}

}  // namespace

void joint_centres_batch(const HumanModel& model,
                         const double* q,
                         Index q_stride,
                         Index n,
                         double* points,
                         Index points_stride,
                         SimdKernel kernel) {
  static const BlockFunction best = block_function(SimdKernel::best);
  const BlockFunction block = kernel == SimdKernel::best ? best : block_function(kernel);
  check_argument(block != nullptr, "joint_centres_batch(): kernel not supported on this CPU");
  for (Index i = 0; i < n; i += kLanes) {
    const int count = int(std::min<Index>(kLanes, n - i));
    block(model, q + i * q_stride, q_stride, count, points + i * points_stride, points_stride);
  }
}

}  // namespace detail

void forward_kinematics_batch(const HumanModel& model,
                              const Eigen::Ref<const Matrix>& positions,
                              Matrix* points,
                              Matrix* palm_orientations) {
  const Index n = positions.cols();
  points->resize(3 * kNumPoints, n);
  if (!palm_orientations) {
    detail::joint_centres_batch(model, positions.data(), positions.outerStride(), n, points->data(),
                                3 * kNumPoints);
    return;
  }
  palm_orientations->resize(4, n);
  KinematicsData data;
  for (Index i = 0; i < n; ++i) {
    forward_kinematics(model, positions.col(i), &data);
    for (int k = 0; k < kNumPoints; ++k) points->block<3, 1>(3 * k, i) = data.points[k];
    const Quaternion qt = data.palm_orientation();
    palm_orientations->col(i) << qt.w(), qt.x(), qt.y(), qt.z();
  }
}

}  // namespace reachcast
