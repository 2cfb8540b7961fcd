#include "reachcast/experiments/methods.hpp"

#include <algorithm>
#include <set>

#include "reachcast/core/error.hpp"

namespace reachcast {
namespace {

constexpr const char* kValidNames =
    "ioc, aggressive, conservative, min-jerk, nearest-neighbour, gmm-gmr-P, gmm-gmr-joint-P "
    "(P = prefix percentage 1..100)";

/// Integer percentage in [1, 100] from the whole of `text`; −1 otherwise.
int parse_percent(const std::string& text) {
  if (text.empty() || text.size() > 3) return -1;
  if (!std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  const int p = std::stoi(text);
  return p >= 1 && p <= 100 ? p : -1;
}

}  // namespace

std::vector<std::string> default_methods() {
  return {"ioc",
          "aggressive",
          "conservative",
          "min-jerk",
          "nearest-neighbour",
          "gmm-gmr-5",
          "gmm-gmr-10",
          "gmm-gmr-30",
          "gmm-gmr-joint-5",
          "gmm-gmr-joint-10",
          "gmm-gmr-joint-30"};
}

MethodSpec parse_method(const std::string& name) {
  MethodSpec spec;
  spec.name = name;
  if (name == "ioc") {
    spec.kind = MethodKind::ioc;
  } else if (name == "aggressive") {
    spec.kind = MethodKind::aggressive;
  } else if (name == "conservative") {
    spec.kind = MethodKind::conservative;
  } else if (name == "min-jerk") {
    spec.kind = MethodKind::min_jerk;
  } else if (name == "nearest-neighbour") {
    spec.kind = MethodKind::nearest_neighbour;
  } else {
    const std::string joint = "gmm-gmr-joint-", active = "gmm-gmr-";
    int percent = -1;
    if (name.rfind(joint, 0) == 0) {
      spec.kind = MethodKind::gmm_gmr_joint;
      percent = parse_percent(name.substr(joint.size()));
    } else if (name.rfind(active, 0) == 0) {
      spec.kind = MethodKind::gmm_gmr;
      percent = parse_percent(name.substr(active.size()));
    }
    check_input(percent > 0, "--methods: unknown method '", name, "', expected one of ",
                kValidNames);
    spec.prefix = percent / 100.0;
  }
  return spec;
}

std::vector<MethodSpec> parse_methods(const std::vector<std::string>& names) {
  check_input(!names.empty(), "--methods: empty list, expected one or more of ", kValidNames);
  std::vector<MethodSpec> specs;
  std::set<std::string> seen;
  for (const auto& n : names) {
    check_input(seen.insert(n).second, "--methods: '", n,
                "' is listed twice, expected each method once");
    specs.push_back(parse_method(n));
  }
  return specs;
}

std::string condition_name(const std::string& method, bool replan) {
  return method + (replan ? "-replan" : "-noreplan");
}

}  // namespace reachcast
