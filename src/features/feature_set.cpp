#include "reachcast/features/feature_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kPad = 3;                  // padding on each side: half the 7-point jerk stencil
constexpr double kDistanceCutoff = 0.8;  // metres, distance map of the reference
// Rounding margin (m) of the broad phase's bounding spheres: keeps them conservative.
constexpr double kBoundMargin = 1e-9;

const char* const kPointNames[4] = {"pelvis", "wrist", "elbow", "shoulder"};

// Angle difference a − b wrapped into (−π, π]; the fast path is the common small difference.
inline double wrapped_difference(double a, double b) {
  double d = a - b;
  if (d > kPi || d <= -kPi) d -= 2.0 * kPi * std::ceil((d - kPi) / (2.0 * kPi));
  return d;
}

// Smoothness sums of a Rows × (n + 2·kPad) column-major block p (column stride `stride`,
// column kPad + i = waypoint i), unscaled: out[0] = Σ_{i<N−1} ‖p[i+1] − p[i]‖², then
// Σ_i ‖v_i‖², Σ_i ‖a_i‖², Σ_i ‖j_i‖² of the stencils without their dt factors. One pass over
// the columns; the sums are kept per row (vectorisable) and added up over the rows at the end,
// a fixed order, so results are deterministic (they differ from a plain Eigen squaredNorm by
// reassociation only).
template <int Rows>
void stencil_sums(const double* p, Index stride, Index n, double out[4]) {
  double len[Rows] = {}, vel[Rows] = {}, acc[Rows] = {}, jerk[Rows] = {};
  for (Index i = 0; i < n; ++i) {
    const double* c = p + i * stride;  // columns i .. i + 6: p[i−3] .. p[i+3]
    for (int r = 0; r < Rows; ++r) {
      const double m3 = c[r], m2 = c[stride + r], m1 = c[2 * stride + r], z = c[3 * stride + r],
                   p1 = c[4 * stride + r], p2 = c[5 * stride + r], p3 = c[6 * stride + r];
      // For i = N − 1, p1 is the padding copy of z: the increment is exactly 0.
      const double d = p1 - z, v = p1 - m1, a = m2 - m1 - p1 + p2, j = m1 + m2 - m3 - p1 - p2 + p3;
      len[r] += d * d;
      vel[r] += v * v;
      acc[r] += a * a;
      jerk[r] += j * j;
    }
  }
  out[0] = out[1] = out[2] = out[3] = 0.0;
  for (int r = 0; r < Rows; ++r) {
    out[0] += len[r];
    out[1] += vel[r];
    out[2] += acc[r];
    out[3] += jerk[r];
  }
}
}  // namespace

void FeatureSetOptions::validate() const {
  check_option(std::isfinite(obstacle_clearance) && obstacle_clearance > 0,
               "FeatureSetOptions.obstacle_clearance: found ", obstacle_clearance,
               ", expected a finite clearance > 0 (metres)");
  check_option(smoothness || distance || posture || obstacle,
               "FeatureSetOptions: found all feature groups disabled, expected at least one of "
               "smoothness, distance, posture, obstacle");
}

const std::vector<std::string>& all_feature_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"smoothness/config_length",       "smoothness/config_velocity",
                                  "smoothness/config_acceleration", "smoothness/config_jerk",
                                  "smoothness/task_length",         "smoothness/task_velocity",
                                  "smoothness/task_acceleration",   "smoothness/task_jerk"};
    for (const char* a : kPointNames) {
      for (const char* b : kPointNames) n.push_back(std::string("distance/") + a + "-" + b);
    }
    for (int d : posture_dofs()) n.push_back("posture/" + std::string(dof_names()[d]));
    n.push_back("obstacle/penetration");
    return n;
  }();
  return names;
}

const std::array<int, kNumPostureFeatures>& posture_dofs() {
  static const std::array<int, kNumPostureFeatures> dofs = {
      dof::kTorsoX, dof::kTorsoZ, dof::kTorsoY, dof::kShoulderY1, dof::kShoulderX, dof::kShoulderY2,
      dof::kElbowZ, dof::kElbowX, dof::kElbowY, dof::kWristZ,     dof::kWristX,    dof::kWristY};
  return dofs;
}

const std::array<Point, 4>& distance_points() {
  static const std::array<Point, 4> points = {Point::pelvis, Point::wrist, Point::elbow,
                                              Point::shoulder};
  return points;
}

// Distance map of the reference (HRICS_human_features.cpp, DistanceFeature::getFeatures).
double distance_potential(double d) {
  constexpr double kRate = 1.791759469228055 / 0.16;  // ln 6 / 0.16
  return d < kDistanceCutoff ? 5.0 * std::exp(-kRate * d) : 0.0;
}

FeatureSet::FeatureSet(const FeatureSetOptions& options) : options_(options) {
  options_.validate();
  const auto& all = all_feature_names();
  auto add = [&](bool enabled, int first, int count, int* offset) {
    if (!enabled) return;
    *offset = int(names_.size());
    names_.insert(names_.end(), all.begin() + first, all.begin() + first + count);
  };
  add(options_.smoothness, 0, kNumSmoothnessFeatures, &smoothness_);
  add(options_.distance, kNumSmoothnessFeatures, kNumDistanceFeatures, &distance_);
  add(options_.posture, kNumSmoothnessFeatures + kNumDistanceFeatures, kNumPostureFeatures,
      &posture_);
  add(options_.obstacle, kNumFeatures - 1, 1, &obstacle_);
}

int FeatureSet::index(std::string_view name) const {
  for (int k = 0; k < size(); ++k) {
    if (names_[k] == name) return k;
  }
  const auto& all = all_feature_names();
  const bool known = std::find(all.begin(), all.end(), name) != all.end();
  check_input(!known, "feature '", name,
              "': found a feature of a group disabled in FeatureSetOptions, expected one of the "
              "set's ",
              size(), " enabled features");
  throw InputError(detail::concat("feature '", name,
                                  "': unknown name, expected one of smoothness/config_length, "
                                  "smoothness/task_jerk, distance/wrist-elbow, posture/rElbowZ, "
                                  "obstacle/penetration, ... (",
                                  kNumFeatures, " names, see all_feature_names())"));
}

FeatureWorkspace FeatureSet::make_workspace(Index num_waypoints) const {
  FeatureWorkspace ws;
  ws.padded.resize(kNumDof, num_waypoints + 2 * kPad);
  ws.points.resize(3 * kNumPoints, num_waypoints + 2 * kPad);
  ws.spheres.reserve(64);
  ws.colliders.reserve(64);
  ws.near.reserve(64);
  ws.active.reserve(64);
  ws.active_distance.reserve(64);
  return ws;
}

void FeatureSet::evaluate(const Trajectory& trajectory,
                          const FeatureContext& context,
                          FeatureWorkspace* workspace,
                          Eigen::Ref<Vector> phi) const {
  evaluate_impl(trajectory, context, nullptr, workspace, nullptr, phi);
}

double FeatureSet::evaluate_weighted(const Trajectory& trajectory,
                                     const FeatureContext& context,
                                     const Vector& weights,
                                     FeatureWorkspace* workspace,
                                     Eigen::Ref<Vector> per_waypoint,
                                     Eigen::Ref<Vector> phi) const {
  check_argument(weights.size() == size(), "FeatureSet::evaluate_weighted: weights has ",
                 weights.size(), " entries, expected ", size());
  check_argument(per_waypoint.size() == trajectory.num_waypoints(),
                 "FeatureSet::evaluate_weighted: per_waypoint has ", per_waypoint.size(),
                 " entries, expected one per waypoint (", trajectory.num_waypoints(), ")");
  return evaluate_impl(trajectory, context, weights.data(), workspace, per_waypoint.data(), phi);
}

// Definitions (reference §2.1, §2.2, §3). q_i: waypoint i (i = 0..N−1), x_i: wrist centre,
// dt: time step. Padded sequence p: 3 history configurations (or copies of q_0), q_0..q_{N−1},
// 3 copies of q_{N−1}. Stencils (DIFF_RULES2 of the original), at every original waypoint:
//   v_i = (p[i+1] − p[i−1]) / (2dt)
//   a_i = (p[i−2] − p[i−1] − p[i+1] + p[i+2]) / (3dt²)
//   j_i = (−p[i−3] + p[i−2] + p[i−1] − p[i+1] − p[i+2] + p[i+3]) / (6dt³)
// smoothness/config_length       = Σ_{i<N−1} ‖q_{i+1} − q_i‖²      (squared increments, no dt)
// smoothness/config_{vel,acc,jerk} = Σ_i ‖v_i‖² dt, Σ_i ‖a_i‖² dt, Σ_i ‖j_i‖² dt  (all 23 DoFs)
// smoothness/task_length         = Σ_{i<N−1} ‖x_{i+1} − x_i‖       (polyline length)
// smoothness/task_{vel,acc,jerk} = the same stencils on the padded wrist path
// distance/a-b   = Σ_i f(‖x_a(q_i) − x_b(partner)‖) dt, f(d) = 5·6^(−d/0.16) for d < 0.8, else 0
// posture/k      = Σ_i |wrap(q_k,i − q_rest,k)| dt   (wrap into (−π, π] for circular DoFs)
// obstacle/penetration = Σ_i Σ_j c(d_ij) dt, d_ij = min(scene, partner body signed distance of
//   sphere centre j) − r_j, c the CHOMP potential (obstacle_potential). The original multiplied
//   c by the sphere's speed ‖ẋ_j‖ and accumulated a running sum over the spheres (reference §2.2,
//   §8.10), and used −10d + ε/2 inside obstacles; we do neither: with the speed factor a static
//   arm in collision costs nothing, and the running sum weights spheres by their order. The
//   hand's spheres skip the goal obstacle during the last contact.window seconds (contact rule).
double FeatureSet::evaluate_impl(const Trajectory& trajectory,
                                 const FeatureContext& context,
                                 const double* weights,
                                 FeatureWorkspace* workspace,
                                 double* per_waypoint,
                                 Eigen::Ref<Vector> phi) const {
  check_argument(context.model != nullptr, "FeatureSet::evaluate: FeatureContext.model is null");
  check_argument(workspace != nullptr, "FeatureSet::evaluate: workspace is null");
  check_argument(trajectory.positions.rows() == kNumDof, "FeatureSet::evaluate: trajectory has ",
                 trajectory.positions.rows(), " rows, expected ", kNumDof);
  check_argument(trajectory.num_waypoints() >= 1,
                 "FeatureSet::evaluate: trajectory has no waypoint");
  check_argument(std::isfinite(trajectory.dt) && trajectory.dt > 0,
                 "FeatureSet::evaluate: trajectory dt is ", trajectory.dt, ", expected > 0");
  check_argument(phi.size() == size(), "FeatureSet::evaluate: phi has ", phi.size(),
                 " entries, expected ", size());
  check_argument(context.history.cols() == 0 || context.history.rows() == kNumDof,
                 "FeatureSet::evaluate: history has ", context.history.rows(), " rows, expected ",
                 kNumDof);

  const HumanModel& model = *context.model;
  FeatureWorkspace& ws = *workspace;
  const Matrix& q = trajectory.positions;
  const Index n = q.cols();
  const Index padded_cols = n + 2 * kPad;
  const double dt = trajectory.dt;
  const double eps = options_.obstacle_clearance;
  phi.setZero();
  ws.in_collision = false;

  // Padded configurations.
  if (ws.padded.cols() < padded_cols) ws.padded.resize(kNumDof, padded_cols);
  const Index h = context.history.cols();
  for (int k = 0; k < kPad; ++k) {
    if (h == 0) {
      ws.padded.col(k) = q.col(0);
    } else {
      ws.padded.col(k) = context.history.col(std::max<Index>(0, h - kPad + k));
    }
  }
  ws.padded.middleCols(kPad, n) = q;
  for (int k = 0; k < kPad; ++k) ws.padded.col(kPad + n + k) = q.col(n - 1);

  const bool partner = context.has_partner;
  const bool distances = distance_ >= 0 && partner;
  const Scene* scene = (context.scene && !context.scene->empty()) ? context.scene : nullptr;
  const bool obstacles = obstacle_ >= 0 && (scene || partner);
  const bool need_fk = smoothness_ >= 0 || distances || obstacles;
  if (need_fk && ws.points.cols() < padded_cols) ws.points.resize(3 * kNumPoints, padded_cols);
  if (partner && (distances || obstacles)) {
    forward_kinematics(model, context.partner, &ws.partner_fk);
  }

  // Broad phase: bounding spheres of obstacles and partner capsules.
  if (obstacles) {
    if (ws.layout_model != &model) {
      ws.layout = arm_sphere_layout(model);
      ws.layout_model = &model;
    }
    ws.spheres.resize(ws.layout.total());
    ws.colliders.clear();
    if (scene) {
      const auto& obs = scene->obstacles();
      for (int o = 0; o < int(obs.size()); ++o) {
        ws.colliders.push_back({obs[o].position, obs[o].bounding_radius(), o, -1});
      }
    }
    if (partner) {
      ws.partner_body = partner_body(model, ws.partner_fk);
      for (int c = 0; c < kNumPartnerCapsules; ++c) {
        const Capsule& cap = ws.partner_body[c];
        ws.colliders.push_back({0.5 * (cap.a + cap.b), bounding_radius(cap), -1, c});
      }
    }
  }

  // Weight k (0 when unweighted: the weighted sums are then ignored).
  auto w = [&](int k) { return weights ? weights[k] : 0.0; };
  const double w_obstacle = obstacle_ >= 0 ? w(obstacle_) : 0.0;
  const auto& pdofs = posture_dofs();
  const auto& dpoints = distance_points();
  const Configuration& rest = model.resting_posture();
  // Per-feature sums and weights of the distance and posture terms in locals (phi may alias
  // anything, so accumulating in it would reload and store on every waypoint); each sum runs
  // over the waypoints in the same order as before.
  double distance_sum[kNumDistanceFeatures] = {}, distance_weight[kNumDistanceFeatures] = {};
  Vector3 partner_points[4];
  if (distances) {
    for (int k = 0; k < kNumDistanceFeatures; ++k) distance_weight[k] = w(distance_ + k);
    for (int b = 0; b < 4; ++b) partner_points[b] = ws.partner_fk.point(dpoints[b]);
  }
  double posture_sum[kNumPostureFeatures] = {}, posture_weight[kNumPostureFeatures] = {};
  double posture_rest[kNumPostureFeatures] = {};
  bool posture_circular[kNumPostureFeatures] = {};
  if (posture_ >= 0) {
    for (int m = 0; m < kNumPostureFeatures; ++m) {
      posture_weight[m] = w(posture_ + m);
      posture_rest[m] = rest[pdofs[m]];
      posture_circular[m] = model.is_circular(pdofs[m]);
    }
  }
  const int first_hand = ws.layout.first_hand();
  const int segment_begin[3] = {0, ws.layout.upper_arm, first_hand};
  const int segment_end[3] = {ws.layout.upper_arm, first_hand, ws.layout.total()};
  // Segment s of the arm runs from joint centre segment_from[s] to segment_to[s] (arm_spheres).
  const Point segment_from[3] = {Point::shoulder, Point::elbow, Point::wrist};
  const Point segment_to[3] = {Point::elbow, Point::wrist, Point::palm};
  const BodyDimensions& body = model.body();
  const double segment_radius[3] = {body.upper_arm_radius, body.forearm_radius, body.hand_radius};
  const double largest_segment_radius =
      std::max({segment_radius[0], segment_radius[1], segment_radius[2]});
  const double last_time = double(n - 1) * dt;
  const double window =
      context.contact.window * (1.0 + 1e-12) + 1e-12;  // waypoints exactly at the edge count
  const bool contact_rule = context.contact.enabled && context.goal_obstacle >= 0;
  double obstacle_sum = 0.0;

  auto collider_distance = [&](const FeatureWorkspace::Collider& col, const Vector3& point) {
    return col.obstacle >= 0 ? scene->obstacles()[col.obstacle].signed_distance(point)
                             : signed_distance(ws.partner_body[col.capsule], point);
  };

  for (Index i = 0; i < n; ++i) {
    double cost = 0.0;
    if (need_fk) {
      const Configuration qi = q.col(i);
      forward_kinematics(model, qi, &ws.fk);
      for (int k = 0; k < kNumPoints; ++k) {
        ws.points.block<3, 1>(3 * k, kPad + i) = ws.fk.points[k];
      }
    }
    if (distances) {
      for (int a = 0; a < 4; ++a) {
        const Vector3& xa = ws.fk.point(dpoints[a]);
        for (int b = 0; b < 4; ++b) {
          const double d2 = (xa - partner_points[b]).squaredNorm();
          if (d2 >= kDistanceCutoff * kDistanceCutoff) continue;
          const double value = distance_potential(std::sqrt(d2)) * dt;
          const int k = 4 * a + b;
          distance_sum[k] += value;
          cost += distance_weight[k] * value;
        }
      }
    }
    if (posture_ >= 0) {
      for (int m = 0; m < kNumPostureFeatures; ++m) {
        const double qd = q(pdofs[m], i);
        const double diff =
            posture_circular[m] ? wrapped_difference(qd, posture_rest[m]) : qd - posture_rest[m];
        const double value = std::abs(diff) * dt;
        posture_sum[m] += value;
        cost += posture_weight[m] * value;
      }
    }
    if (obstacles) {
      const bool in_window = contact_rule && last_time - double(i) * dt <= window;
      bool spheres_placed = false;  // arm spheres are placed only for segments near a collider
      double waypoint_sum = 0.0;
      // Arm-level broad phase: a ball around the four joint centres of the arm contains the
      // segments, so the ball grown by the largest sphere radius contains every arm sphere;
      // colliders whose bounding sphere is farther than ε from it are skipped for all segments.
      const Vector3* joints[4] = {&ws.fk.point(Point::shoulder), &ws.fk.point(Point::elbow),
                                  &ws.fk.point(Point::wrist), &ws.fk.point(Point::palm)};
      Vector3 low = *joints[0], high = *joints[0];
      for (int k = 1; k < 4; ++k) {
        low = low.cwiseMin(*joints[k]);
        high = high.cwiseMax(*joints[k]);
      }
      const Vector3 arm_centre = 0.5 * (low + high);
      double arm_far2 = 0.0;
      for (const Vector3* x : joints)
        arm_far2 = std::max(arm_far2, (*x - arm_centre).squaredNorm());
      const double arm_radius = std::sqrt(arm_far2) + largest_segment_radius + kBoundMargin;
      ws.near.clear();
      for (int c = 0; c < int(ws.colliders.size()); ++c) {
        const auto& col = ws.colliders[c];
        const double reach = arm_radius + col.bound + eps;
        if ((arm_centre - col.centre).squaredNorm() < reach * reach) ws.near.push_back(c);
      }
      for (int s = 0; s < 3 && !ws.near.empty(); ++s) {
        const int begin = segment_begin[s], end = segment_end[s];
        if (begin >= end) continue;
        // Bounding sphere of the segment's spheres, from the segment's end points: the spheres
        // lie on the segment with the segment's radius, so the midpoint's ball of half the
        // length plus that radius (plus a rounding margin) contains them all.
        const Vector3& from = ws.fk.point(segment_from[s]);
        const Vector3& to = ws.fk.point(segment_to[s]);
        const Vector3 centre = 0.5 * (from + to);
        const double radius = 0.5 * (to - from).norm() + segment_radius[s] + kBoundMargin;
        // Broad phase: bounding spheres, then the exact signed distance s_c of the segment's
        // centre. Signed distances are 1-Lipschitz, so a sphere at distance o from the centre
        // has clearance ≥ s_c − o − r: segments and spheres that cannot come within ε skip.
        // Skipping is exact: a skipped collider's distance is ≥ ε (potential 0) or not below the
        // clearance found, so the clearance is the minimum over all colliders either way.
        ws.active.clear();
        ws.active_distance.clear();
        const bool skip_goal = in_window && s == 2;
        for (const int c : ws.near) {
          const auto& col = ws.colliders[c];
          if (skip_goal && col.obstacle == context.goal_obstacle) continue;
          const double reach = radius + col.bound + eps;
          if ((centre - col.centre).squaredNorm() >= reach * reach) continue;
          const double sd = collider_distance(col, centre);
          if (sd - radius >= eps) continue;
          ws.active.push_back(c);
          ws.active_distance.push_back(sd);
        }
        if (ws.active.empty()) continue;
        if (!spheres_placed) {
          arm_spheres(model, ws.layout, ws.fk, ws.spheres.data());
          spheres_placed = true;
        }
        for (int j = begin; j < end; ++j) {
          const Sphere& sphere = ws.spheres[j];
          const double offset = (sphere.centre - centre).norm() + sphere.radius;
          double clearance = std::numeric_limits<double>::infinity();
          for (size_t a = 0; a < ws.active.size(); ++a) {
            const double lower = ws.active_distance[a] - offset;
            if (lower >= eps || lower >= clearance) continue;
            clearance =
                std::min(clearance, collider_distance(ws.colliders[ws.active[a]], sphere.centre) -
                                        sphere.radius);
          }
          if (clearance < 0.0) ws.in_collision = true;
          waypoint_sum += obstacle_potential(clearance, eps);
        }
      }
      const double value = waypoint_sum * dt;
      obstacle_sum += value;
      cost += w_obstacle * value;
    }
    if (per_waypoint) per_waypoint[i] = cost;
  }
  if (obstacle_ >= 0) phi[obstacle_] = obstacle_sum;
  if (distances) {
    for (int k = 0; k < kNumDistanceFeatures; ++k) phi[distance_ + k] = distance_sum[k];
  }
  if (posture_ >= 0) {
    for (int m = 0; m < kNumPostureFeatures; ++m) phi[posture_ + m] = posture_sum[m];
  }

  double total = 0.0;
  if (per_waypoint) {
    for (Index i = 0; i < n; ++i) total += per_waypoint[i];
  }

  if (smoothness_ >= 0) {
    // Padding of the joint centres: history configurations or copies of waypoint 0 before,
    // copies of the last waypoint after.
    for (int k = 0; k < kPad; ++k) {
      if (h == 0) {
        ws.points.col(k) = ws.points.col(kPad);
      } else {
        const Configuration qh = ws.padded.col(k);
        forward_kinematics(model, qh, &ws.fk);
        for (int p = 0; p < kNumPoints; ++p) ws.points.block<3, 1>(3 * p, k) = ws.fk.points[p];
      }
      ws.points.col(kPad + n + k) = ws.points.col(kPad + n - 1);
    }
    const double inv_dt = 1.0 / dt;
    const double c_vel = inv_dt / 4.0;                    // dt / (2dt)²
    const double c_acc = inv_dt * inv_dt * inv_dt / 9.0;  // dt / (3dt²)²
    const double c_jerk = c_acc * inv_dt * inv_dt / 4.0;  // dt / (6dt³)²
    double s[kNumSmoothnessFeatures] = {};
    double cfg_sums[4], wrist_sums[4];
    stencil_sums<kNumDof>(ws.padded.data(), ws.padded.rows(), n, cfg_sums);
    stencil_sums<3>(ws.points.data() + 3 * int(Point::wrist), ws.points.rows(), n, wrist_sums);
    s[0] = cfg_sums[0];
    s[1] = cfg_sums[1] * c_vel;
    s[2] = cfg_sums[2] * c_acc;
    s[3] = cfg_sums[3] * c_jerk;
    if (n > 1) {
      const auto wrist = ws.points.block(3 * int(Point::wrist), 0, 3, padded_cols);
      s[4] = (wrist.middleCols(kPad + 1, n - 1) - wrist.middleCols(kPad, n - 1))
                 .colwise()
                 .norm()
                 .sum();
    }
    s[5] = wrist_sums[1] * c_vel;
    s[6] = wrist_sums[2] * c_acc;
    s[7] = wrist_sums[3] * c_jerk;
    double smooth_cost = 0.0;
    for (int k = 0; k < kNumSmoothnessFeatures; ++k) {
      phi[smoothness_ + k] = s[k];
      smooth_cost += w(smoothness_ + k) * s[k];
    }
    if (per_waypoint) {
      const double share = smooth_cost / double(n);
      for (Index i = 0; i < n; ++i) per_waypoint[i] += share;
      total += smooth_cost;
    }
  }
  return total;
}

}  // namespace reachcast
