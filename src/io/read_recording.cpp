#include "reachcast/io/read_recording.hpp"

#include "reachcast/core/error.hpp"
#include "reachcast/core/input.hpp"

namespace reachcast {
namespace {

// Field count and 1-based line number of the first non-blank line (0 fields if
// there is none). Blank means only spaces, tabs and '\r', as the CSV reader
// skips.
std::pair<int, int> first_data_line(std::string_view text) {
  int line = 0;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line;
    const std::string_view row = text.substr(begin, end - begin);
    if (row.find_first_not_of(" \t\r") != std::string_view::npos) {
      int fields = 1;
      for (char c : row) fields += c == ',';
      return {fields, line};
    }
    begin = end + 1;
  }
  return {0, line};
}

const HumanModel& model_or_default(const HumanModel* model) {
  if (model) return *model;
  static const HumanModel default_model = HumanModel::load_default();
  return default_model;
}

}  // namespace

Recording read_recording(const std::string& path,
                         const RecordingOptions& options,
                         const FitOptions& fit) {
  options.validate();
  return parse_recording(
      read_input_file(path, "recording CSV", {kMaxRecordingBytes, kMaxLineBytes}), path, options,
      fit);
}

Recording parse_recording(std::string_view text,
                          const std::string& source,
                          const RecordingOptions& options,
                          const FitOptions& fit) {
  options.validate();
  fit.validate();
  const auto [fields, line] = first_data_line(text);
  if (fields == kJointCentreColumns) {
    const HumanModel& model = model_or_default(options.model);
    Recording r = fit_configurations(
        parse_joint_centre_csv(text, source, options.joint_centre_rate), model, fit);
    RecordingOptions clean = options;
    clean.repair_euler = false;  // the warm-started fit is continuous
    clean.model = &model;
    clean_recording(&r, clean);
    return r;
  }
  // An empty file gets the configuration reader's message.
  check_input(fields == 0 || fields == kRecordingColumns, source, ":", line, ": found ", fields,
              " fields, expected ", kRecordingColumns,
              " (configuration CSV: time step and 49 configuration values) or ",
              kJointCentreColumns,
              " (joint-centre CSV: shoulder, elbow, wrist, hand marker x y z)");
  return parse_configuration_csv(text, source, options);
}

}  // namespace reachcast
