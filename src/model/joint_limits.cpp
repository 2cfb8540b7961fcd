#include "reachcast/model/joint_limits.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

#include "../core/detail/json_input.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/model/human_model.hpp"

namespace reachcast {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double number_field(const nlohmann::json& object,
                    const std::string& path,
                    const std::string& dof,
                    const char* key) {
  check_input(object.contains(key), path, ": field '", dof, ".", key,
              "' is missing (expected a number)");
  const auto& v = object.at(key);
  check_input(v.is_number() && std::isfinite(v.get<double>()) &&
                  std::abs(v.get<double>()) <= kMaxCoordinate,
              path, ": field '", dof, ".", key, "': expected a number in [-", kMaxCoordinate, ", ",
              kMaxCoordinate, "] (m or rad), found ", detail::shown_json(v));
  return v.get<double>();
}

bool bool_field(const nlohmann::json& object,
                const std::string& path,
                const std::string& dof,
                const char* key,
                bool fallback) {
  if (!object.contains(key)) return fallback;
  const auto& v = object.at(key);
  check_input(v.is_boolean(), path, ": field '", dof, ".", key, "': expected true or false, found ",
              detail::shown_json(v));
  return v.get<bool>();
}

}  // namespace

double wrap_into(double angle, double lower) {
  double r = angle - kTwoPi * std::floor((angle - lower) / kTwoPi);
  // Rounding can land on the open end.
  if (r >= lower + kTwoPi) r -= kTwoPi;
  if (r < lower) r = lower;
  return r;
}

bool JointLimits::contains(const Configuration& q, double tol) const {
  for (int i = 0; i < kNumDof; ++i) {
    if (bounded(i) && (q[i] < lower[i] - tol || q[i] > upper[i] + tol)) return false;
  }
  return true;
}

Configuration JointLimits::clamp(const Configuration& q) const {
  Configuration out = q;
  for (int i = 0; i < kNumDof; ++i) {
    if (bounded(i)) out[i] = std::min(std::max(q[i], lower[i]), upper[i]);
  }
  return out;
}

Configuration JointLimits::range() const {
  Configuration r;
  for (int i = 0; i < kNumDof; ++i) r[i] = bounded(i) ? upper[i] - lower[i] : kTwoPi;
  return r;
}

void JointLimits::save(const std::string& path) const {
  write_file_atomically(path, to_json() + "\n");
}

std::string JointLimits::to_json() const {
  nlohmann::ordered_json j;
  j["source"] = source;
  j["margin"] = margin;
  for (int i = 0; i < kNumDof; ++i) {
    // nlohmann writes doubles in their shortest exact form: they read back bit
    // for bit.
    j[std::string(dof_names()[size_t(i)])] = {{"lower", lower[i]},
                                              {"upper", upper[i]},
                                              {"bounded", bounded(i)},
                                              {"circular", circular(i)}};
  }
  return j.dump(2);
}

JointLimits JointLimits::load(const std::string& path) {
  return from_json(read_input_file(path, "joint-limits JSON", {kMaxJsonBytes}), path);
}

JointLimits JointLimits::from_json(const std::string& text, const std::string& path) {
  const auto j = detail::parse_json_input<nlohmann::json>(text, path);
  check_input(j.is_object(), path, ": expected a JSON object keyed by DoF name, found ",
              detail::shown_json(j));
  JointLimits limits;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "source") {
      check_input(it->is_string(), path, ": field 'source': expected a string, found ",
                  detail::shown_json(*it));
      limits.source = it->get<std::string>();
    } else if (it.key() == "margin") {
      check_input(it->is_number() && std::isfinite(it->get<double>()) && it->get<double>() >= 0 &&
                      it->get<double>() <= kMaxCoordinate,
                  path, ": field 'margin': expected a number in [0, ", kMaxCoordinate, "], found ",
                  detail::shown_json(*it));
      limits.margin = it->get<double>();
    } else {
      bool known = false;
      for (const auto& name : dof_names()) known = known || name == it.key();
      check_input(known, path, ": field '", excerpt(it.key()),
                  "' is not a DoF name (expected 'source', 'margin' or a DoF such as "
                  "'rShoulderY1')");
    }
  }
  for (int i = 0; i < kNumDof; ++i) {
    const std::string name(dof_names()[size_t(i)]);
    check_input(j.contains(name), path, ": field '", name,
                "' is missing (expected {\"lower\": number, \"upper\": number})");
    const auto& d = j.at(name);
    check_input(d.is_object(), path, ": field '", name,
                "': expected an object {\"lower\", \"upper\"}, found ", detail::shown_json(d));
    limits.lower[i] = number_field(d, path, name, "lower");
    limits.upper[i] = number_field(d, path, name, "upper");
    limits.bounded[size_t(i)] = bool_field(d, path, name, "bounded", true);
    limits.circular[size_t(i)] = bool_field(d, path, name, "circular", false);
    check_input(limits.lower[i] <= limits.upper[i], path, ": field '", name, "': lower ",
                limits.lower[i], " is greater than upper ", limits.upper[i],
                " (expected lower <= upper)");
  }
  return limits;
}

JointLimits limits_including(const JointLimits& limits, const Configuration& q, double margin) {
  JointLimits out = limits;
  for (int d = 0; d < kNumDof; ++d) {
    if (!out.bounded[d]) continue;
    out.lower[d] = std::min(out.lower[d], q[d] - margin);
    out.upper[d] = std::max(out.upper[d], q[d] + margin);
  }
  return out;
}

std::string default_limits_path() {
  return (std::filesystem::path(HumanModel::default_urdf_path()).parent_path() /
          "tro2016_limits.json")
      .string();
}

}  // namespace reachcast
