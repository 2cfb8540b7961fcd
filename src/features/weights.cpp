#include "reachcast/features/weights.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "../core/detail/json_input.hpp"
#include "reachcast/core/atomic_file.hpp"
#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"
#include "reachcast/features/feature_set.hpp"

namespace reachcast {
namespace {

using Json = nlohmann::ordered_json;

std::string where(const std::string& source) { return source.empty() ? "weights" : source; }

double read_number(const Json& value, const std::string& file, const std::string& field) {
  check_input(value.is_number(), file, ": ", excerpt(field), ": found ", detail::shown_json(value),
              ", expected a number");
  const double x = value.get<double>();
  check_input(std::isfinite(x), file, ": ", excerpt(field), ": found ", x,
              ", expected a finite number");
  return x;
}

// Map name → number of a JSON object member.
void read_named_numbers(const Json& object,
                        const std::string& file,
                        const std::string& field,
                        std::vector<std::string>* names,
                        std::vector<double>* values) {
  check_input(object.is_object(), file, ": ", field, ": found ", object.type_name(),
              ", expected an object mapping feature names to numbers");
  for (const auto& [name, value] : object.items()) {
    names->push_back(name);
    values->push_back(read_number(value, file, field + "." + name));
  }
}

}  // namespace

Vector FeatureWeights::effective_weights(const FeatureSet& set, WeightMatch* report) const {
  const auto& all = all_feature_names();
  const auto& names = set.names();
  if (report) *report = {};
  for (const auto& [name, value] : weights) {
    check_input(std::find(all.begin(), all.end(), name) != all.end(), where(source),
                ": weights: found unknown feature '", excerpt(name),
                "', expected names such as smoothness/config_length, distance/wrist-elbow, "
                "posture/rElbowZ, obstacle/penetration");
    if (report && std::find(names.begin(), names.end(), name) == names.end()) {
      report->ignored.push_back(name);
    }
  }
  Vector w = Vector::Zero(set.size());
  for (int k = 0; k < set.size(); ++k) {
    const auto it = weights.find(names[k]);
    if (it == weights.end()) {
      if (report) report->missing.push_back(names[k]);
      continue;
    }
    double scale = 1.0;
    if (normalization.mode != FeatureNormalization::Mode::none) {
      const int j = normalization.find(names[k]);
      check_input(j >= 0 || it->second == 0.0, where(source),
                  ": normalization.scale: found no "
                  "scale for '",
                  excerpt(names[k]), "' (weight ", it->second,
                  "), expected a scale for every weighted feature in mode ",
                  to_string(normalization.mode));
      scale = j >= 0 ? normalization.scale[j] : 0.0;
    }
    w[k] = it->second * scale;
  }
  return w;
}

FeatureWeights FeatureWeights::from_vector(const FeatureSet& set,
                                           const Eigen::Ref<const Vector>& values,
                                           FeatureNormalization normalization) {
  check_argument(values.size() == set.size(), "FeatureWeights::from_vector: ", values.size(),
                 " values, expected ", set.size());
  FeatureWeights fw;
  for (int k = 0; k < set.size(); ++k) fw.weights[set.names()[k]] = values[k];
  fw.normalization = std::move(normalization);
  return fw;
}

FeatureWeights load_weights(const std::string& path) {
  return parse_weights(read_input_file(path, "weights JSON", {kMaxJsonBytes}), path);
}

FeatureWeights parse_weights(const std::string& text, const std::string& path) {
  const Json doc = detail::parse_json_input<Json>(text, path);
  check_input(doc.is_object(), path, ": found a JSON ", doc.type_name(),
              ", expected an object with a 'weights' member");
  check_input(doc.contains("weights"), path,
              ": found no 'weights' member, expected 'weights': {feature name: number}");
  FeatureWeights fw;
  fw.source = path;
  std::vector<std::string> names;
  std::vector<double> values;
  read_named_numbers(doc.at("weights"), path, "weights", &names, &values);
  for (size_t k = 0; k < names.size(); ++k) fw.weights[names[k]] = values[k];

  if (doc.contains("normalization")) {
    const Json& n = doc.at("normalization");
    check_input(n.is_object(), path, ": normalization: found ", detail::shown_json(n),
                ", expected an object {mode, scale}");
    auto& norm = fw.normalization;
    check_input(n.contains("mode") && n.at("mode").is_string(), path,
                ": normalization.mode: missing or not a string, expected none, range or fixed");
    norm.mode = parse_normalization_mode(excerpt(n.at("mode").get<std::string>()),
                                         path + ": normalization.mode");
    if (n.contains("scale")) {
      std::vector<double> scale;
      read_named_numbers(n.at("scale"), path, "normalization.scale", &norm.names, &scale);
      norm.scale = Eigen::Map<const Vector>(scale.data(), Index(scale.size()));
    } else {
      check_input(norm.mode == FeatureNormalization::Mode::none, path,
                  ": normalization.scale: missing, expected a scale per feature in mode ",
                  to_string(norm.mode));
    }
    norm.offset = Vector::Zero(norm.scale.size());
    if (n.contains("offset")) {
      const Json& off = n.at("offset");
      check_input(off.is_object(), path, ": normalization.offset: found ", off.type_name(),
                  ", expected an object mapping feature names to numbers");
      for (const auto& [name, value] : off.items()) {
        const int j = norm.find(name);
        check_input(j >= 0, path, ": normalization.offset.", excerpt(name),
                    ": found a name without a scale, expected names of normalization.scale");
        norm.offset[j] = read_number(value, path, "normalization.offset." + name);
      }
    }
    if (n.contains("zero_range")) {
      const Json& z = n.at("zero_range");
      check_input(z.is_array(), path, ": normalization.zero_range: found ", z.type_name(),
                  ", expected an array of feature names");
      for (const auto& e : z) {
        check_input(e.is_string(), path, ": normalization.zero_range: found ",
                    detail::shown_json(e), ", expected a feature name");
        norm.zero_range.push_back(e.get<std::string>());
      }
    }
  }
  for (const auto& [key, value] : doc.items()) {
    if (key != "weights" && key != "normalization") fw.info[key] = value.dump();
  }
  return fw;
}

void save_weights(const FeatureWeights& weights, const std::string& path) {
  Json doc = Json::object();
  Json& w = doc["weights"] = Json::object();
  for (const auto& [name, value] : weights.weights) w[name] = value;
  const auto& norm = weights.normalization;
  check_argument(norm.scale.size() == Index(norm.names.size()), "save_weights: normalization has ",
                 norm.names.size(), " names and ", norm.scale.size(), " scales");
  Json& n = doc["normalization"] = Json::object();
  n["mode"] = to_string(norm.mode);
  Json& scale = n["scale"] = Json::object();
  for (size_t k = 0; k < norm.names.size(); ++k) scale[norm.names[k]] = norm.scale[Index(k)];
  if (norm.offset.size() == norm.scale.size() && norm.offset.size() > 0 &&
      !norm.offset.isZero(0.0)) {
    Json& offset = n["offset"] = Json::object();
    for (size_t k = 0; k < norm.names.size(); ++k) offset[norm.names[k]] = norm.offset[Index(k)];
  }
  n["zero_range"] = norm.zero_range;
  for (const auto& [key, text] : weights.info) {
    check_input(key != "weights" && key != "normalization", path, ": info: member '", key,
                "' is reserved, expected another name");
    try {
      doc[key] = Json::parse(text);
    } catch (const Json::parse_error&) {
      throw InputError(detail::concat(path, ": info.", key,
                                      ": found text that is not JSON, expected a JSON value"));
    }
  }

  write_file_atomically(path, doc.dump(2) + "\n");
}

}  // namespace reachcast
