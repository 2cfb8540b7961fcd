#include "reachcast/io/joint_centres.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/io/csv.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast {
namespace {

constexpr std::array<int, 6> kArmDofs = {dof::kShoulderY1, dof::kShoulderX, dof::kShoulderY2,
                                         dof::kElbowZ,     dof::kElbowX,    dof::kElbowY};
constexpr std::array<int, 3> kWristDofs = {dof::kWristZ, dof::kWristX, dof::kWristY};

Vector3 joint_axis(const HumanModel& model, const KinematicsData& fk, int i) {
  const Joint& j = model.joint(i);
  return j.axis_sign * fk.joint_rotation[size_t(i)].col(j.axis_index);
}

Vector3 hand_direction(const KinematicsData& fk) { return -fk.hand_rotation.col(1); }

// Residual and Jacobian of one stage: elbow and wrist positions (arm) or hand
// direction (wrist).
template <int N, int R>
void stage_residual(const HumanModel& model,
                    const Configuration& q,
                    bool arm,
                    const Vector3& elbow,
                    const Vector3& wrist,
                    const Vector3& direction,
                    const std::array<int, N>& dofs,
                    Eigen::Matrix<double, R, 1>* r,
                    Eigen::Matrix<double, R, N>* jac) {
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  if (arm) {
    r->template head<3>() = fk.point(Point::elbow) - elbow;
    r->template tail<3>() = fk.point(Point::wrist) - wrist;
  } else {
    r->template head<3>() = hand_direction(fk) - direction;
  }
  if (!jac) return;
  for (int c = 0; c < N; ++c) {
    const int i = dofs[size_t(c)];
    const Vector3 axis = joint_axis(model, fk, i);
    const Vector3& o = fk.joint_position[size_t(i)];
    if (arm) {
      // A joint moves a point only if the point is downstream of it.
      jac->template block<3, 1>(0, c) =
          i < dof::kElbowZ ? Vector3(axis.cross(fk.point(Point::elbow) - o)) : Vector3::Zero();
      jac->template block<3, 1>(3, c) = axis.cross(fk.point(Point::wrist) - o);
    } else {
      jac->template block<3, 1>(0, c) = axis.cross(hand_direction(fk));
    }
  }
}

// Levenberg–Marquardt-style damped Gauss–Newton on the DoFs `dofs` of q.
// Returns true if the residual norm fell below the tolerance or stopped
// decreasing (a stationary point).
template <int N, int R>
bool solve_stage(const HumanModel& model,
                 const FitOptions& options,
                 bool arm,
                 const Vector3& elbow,
                 const Vector3& wrist,
                 const Vector3& direction,
                 const std::array<int, N>& dofs,
                 Configuration* q) {
  Eigen::Matrix<double, R, 1> r, r_try;
  Eigen::Matrix<double, R, N> jac;
  double lambda = 1e-4;
  stage_residual<N, R>(model, *q, arm, elbow, wrist, direction, dofs, &r, &jac);
  double cost = r.squaredNorm();
  for (int it = 0; it < options.max_iterations; ++it) {
    if (std::sqrt(cost) < options.tolerance) return true;
    const Eigen::Matrix<double, N, 1> gradient = jac.transpose() * r;
    if (gradient.norm() < 1e-15) return true;
    Eigen::Matrix<double, N, N> h = jac.transpose() * jac;
    h.diagonal().array() += lambda;
    const Eigen::Matrix<double, N, 1> step = -h.ldlt().solve(gradient);
    Configuration q_try = *q;
    for (int c = 0; c < N; ++c) q_try[dofs[size_t(c)]] += step[c];
    stage_residual<N, R>(model, q_try, arm, elbow, wrist, direction, dofs, &r_try, nullptr);
    const double cost_try = r_try.squaredNorm();
    if (cost_try < cost) {
      *q = q_try;
      lambda = std::max(lambda / 3, 1e-12);
      stage_residual<N, R>(model, *q, arm, elbow, wrist, direction, dofs, &r, &jac);
      cost = cost_try;
    } else {
      lambda *= 4;
      if (lambda > 1e8) return std::sqrt(cost) < 1e-6;
    }
  }
  return std::sqrt(cost) < options.tolerance;
}

void check_rate(double rate, const std::string& source) {
  check_input(rate >= 1.0 / kMaxTimeStep && rate <= 1.0 / kMinTimeStep, source, ": frame rate ",
              rate, " Hz, expected a value in [", 1.0 / kMaxTimeStep, ", ", 1.0 / kMinTimeStep,
              "] Hz");
}

}  // namespace

void FitOptions::validate() const {
  check_option(torso.allFinite(), "FitOptions::torso = (", torso.transpose(), "): must be finite");
  check_option(shoulder_offset.allFinite(), "FitOptions::shoulder_offset = (",
               shoulder_offset.transpose(), "): must be finite");
  check_option(std::isfinite(yaw), "FitOptions::yaw = ", yaw, ": must be finite");
  check_option(max_iterations >= 1, "FitOptions::max_iterations = ", max_iterations,
               ": must be >= 1");
  check_option(tolerance > 0, "FitOptions::tolerance = ", tolerance, ": must be > 0");
}

JointCentreRecording read_joint_centre_csv(const std::string& path, double rate) {
  check_rate(rate, path);
  return parse_joint_centre_csv(
      read_input_file(path, "joint-centre CSV", {kMaxRecordingBytes, kMaxLineBytes}), path, rate);
}

JointCentreRecording parse_joint_centre_csv(std::string_view text,
                                            const std::string& source,
                                            double rate) {
  check_rate(rate, source);
  check_input(
      text.find_first_not_of(" \t\r\n") != std::string_view::npos, source,
      ": empty file (expected rows of 12 comma-separated numbers, the joint-centre format)");
  CsvReadOptions csv;
  csv.expected_columns = 12;
  csv.allow_header = false;
  const CsvTable table = parse_csv(text, source, csv);
  check_input(table.num_rows() >= 2, table.where(0), ": ", table.num_rows(),
              " frame, expected at least 2 (a motion needs a start and an end)");
  static constexpr const char* kPoints[] = {"shoulder", "elbow", "wrist", "marker"};
  for (Index f = 0; f < table.num_rows(); ++f) {
    for (Index c = 0; c < 12; ++c) {
      const double v = table.values(f, c);
      check_input(std::abs(v) <= kMaxCoordinate, table.where(f), ":", c + 1, ": ", kPoints[c / 3],
                  " ", "xyz"[c % 3], " = ", v, ", expected a value in [-", kMaxCoordinate, ", ",
                  kMaxCoordinate, "] (m)");
    }
  }
  JointCentreRecording r;
  r.path = source;
  r.rate = rate;
  r.points = table.values.transpose();
  r.time.resize(size_t(table.num_rows()));
  for (Index f = 0; f < table.num_rows(); ++f) r.time[size_t(f)] = double(f) / rate;
  return r;
}

void write_joint_centre_csv(const std::string& path, const JointCentreRecording& recording) {
  check_argument(recording.points.rows() == 12, "write_joint_centre_csv: ", recording.points.rows(),
                 " rows, expected 12");
  std::string out;
  for (Index f = 0; f < recording.num_frames(); ++f) {
    check_input(recording.points.col(f).allFinite(), path, ": cannot write frame ", f,
                " (expected finite values)");
    append_csv_row(recording.points.col(f), &out);
  }
  write_file_atomically(path, out);
}

Recording fit_configurations(const JointCentreRecording& recording,
                             const HumanModel& model,
                             const FitOptions& options) {
  options.validate();
  const Index frames = recording.num_frames();
  check_input(frames > 0, recording.path, ": no frame to fit");
  double yaw = options.yaw;
  if (options.estimate_yaw) {
    const Vector3 d = recording.wrist(frames - 1) - recording.shoulder(0);
    if (d.head<2>().norm() > 0.01) yaw = std::atan2(d.y(), d.x());
  }

  Recording out;
  out.path = recording.path;
  out.time = recording.time;
  out.positions.resize(kNumDof, frames);
  FitResidual& fit = out.report.fit;
  fit.fitted = true;

  Configuration q = model.resting_posture();
  q[dof::kPelvisRotZ] = yaw;
  q[dof::kTorsoX] = options.torso[0];
  q[dof::kTorsoZ] = options.torso[1];
  q[dof::kTorsoY] = options.torso[2];
  q[dof::kShoulderTransX] = options.shoulder_offset[0];
  q[dof::kShoulderTransY] = options.shoulder_offset[1];
  q[dof::kShoulderTransZ] = options.shoulder_offset[2];
  // The pelvis translations act along the world axes before any rotation, so
  // the shoulder is the pelvis translation plus a fixed offset once yaw, torso
  // and shoulder offsets are held.
  q[dof::kPelvisTransX] = q[dof::kPelvisTransY] = q[dof::kPelvisTransZ] = 0;
  KinematicsData fk;
  forward_kinematics(model, q, &fk);
  const Vector3 shoulder_offset = fk.point(Point::shoulder);

  double elbow_sq = 0, wrist_sq = 0, direction_sq = 0;
  for (Index f = 0; f < frames; ++f) {
    const Vector3 s = recording.shoulder(f), e = recording.elbow(f), w = recording.wrist(f);
    const Vector3 pelvis = s - shoulder_offset;
    for (int a = 0; a < 3; ++a) q[dof::kPelvisTransX + a] = pelvis[a];
    q[dof::kArmTrans] = (e - s).norm();
    q[dof::kForeArmTrans] = (w - e).norm();
    Vector3 direction = recording.marker(f) - w;
    check_input(direction.norm() > 1e-6, recording.path, ":", f + 1,
                ": hand marker coincides with the wrist (expected it beyond "
                "the wrist)");
    direction.normalize();
    bool ok = solve_stage<6, 6>(model, options, true, e, w, direction, kArmDofs, &q);
    ok = solve_stage<3, 3>(model, options, false, e, w, direction, kWristDofs, &q) && ok;
    if (!ok) ++fit.unconverged_frames;
    out.positions.col(f) = q;

    forward_kinematics(model, q, &fk);
    const double de = (fk.point(Point::elbow) - e).norm();
    const double dw = (fk.point(Point::wrist) - w).norm();
    const Vector3 u = hand_direction(fk);
    const double da = std::atan2(u.cross(direction).norm(), u.dot(direction));
    elbow_sq += de * de;
    wrist_sq += dw * dw;
    direction_sq += da * da;
    fit.elbow_max = std::max(fit.elbow_max, de);
    fit.wrist_max = std::max(fit.wrist_max, dw);
    fit.direction_max = std::max(fit.direction_max, da);
  }
  fit.elbow_rms = std::sqrt(elbow_sq / double(frames));
  fit.wrist_rms = std::sqrt(wrist_sq / double(frames));
  fit.direction_rms = std::sqrt(direction_sq / double(frames));

  RecordingOptions clean;
  clean.repair_euler = false;  // the warm-started fit is continuous; this only fills the report
  clean.model = &model;
  clean_recording(&out, clean);
  return out;
}

}  // namespace reachcast
