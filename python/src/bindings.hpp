#pragma once
// What the binding files share: numpy conversions, options from dicts, the Python exceptions of
// input errors, the default model. Conventions: a motion is an N × 23 array (one row per frame, in
// dof_names() order), points are N × K × 3, times are 1-D; arrays are copied in and out.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "reachcast/core/error.hpp"
#include "reachcast/core/options.hpp"
#include "reachcast/core/types.hpp"
#include "reachcast/io/recording.hpp"
#include "reachcast/model/human_model.hpp"
#include "reachcast/scene/scene.hpp"

namespace reachcast::python {

namespace py = pybind11;
namespace fs = std::filesystem;

/// A float64 array in C order (converted from any numeric array).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// R × N column-major matrix from an N × R array (one row per column); a 1-D array of R values is
/// one column. @throws InputError naming `what` for another shape or non-finite values.
Matrix columns_from(const Array& array, Index rows, const char* what);

/// The N × R array of an R × N matrix (columns become rows).
py::array_t<double> rows_of(const Matrix& matrix);

/// The N × K × 3 array of a 3K × N matrix of stacked points.
py::array_t<double> points_of(const Matrix& points, Index num_points);

/// A 1-D array of the values.
py::array_t<double> vector_of(const std::vector<double>& values);

/// `model` or, if null, the shipped model (loaded once).
const HumanModel& model_or_default(const HumanModel* model);

/// An input that is missing (raised as FileNotFoundError, with the CLI's message).
class MissingFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs `read`; an InputError whose message names one of `paths` that does not exist is rethrown
/// as MissingFile with the same message.
template <class F>
auto reading(const std::vector<std::string>& paths, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const InputError& e) {
    const std::string_view message = e.what();
    for (const auto& path : paths) {
      if (!path.empty() && !fs::exists(path) && message.find(path) != std::string_view::npos) {
        throw MissingFile(e.what());
      }
    }
    throw;
  }
}

/// A recording: a Recording object, or a path (str or os.PathLike) read as a 50-column CSV.
Recording recording_from(const py::handle& value);
/// A scene: None (no obstacles), a Scene object, or a path read as scene JSON.
Scene scene_from(const py::handle& value);
/// A path given as str or os.PathLike; empty for None.
std::string path_from(const py::handle& value);

/// An option value as the option tables read it: true/false, numbers that read back exactly,
/// lists comma-separated, dicts as name=value pairs.
std::string option_text(const py::handle& value);

/// The options S of `profile`: "default" or "original-2016". @throws OptionError for another.
template <class S>
S profile_options(const std::string& profile) {
  return options_for<S>(parse_enum<Profile>(profile, "profile"));
}

/// Applies `options` (None, or a dict: option-table key -> value) to `result` in order, as
/// `--set key=value` does. Validation is left to the caller.
/// @throws OptionError for an unknown key or a bad value.
template <class S>
void apply_options(S* result, const py::handle& options) {
  if (options.is_none()) return;
  for (const auto& [key, value] : options.cast<py::dict>()) {
    S::fields().set(result, py::str(key).cast<std::string>(), option_text(value));
  }
}

/// Every field of S as dicts {key, value, help, is_default} (the `reachcast options` listing).
template <class S>
py::list option_list(const S& options) {
  py::list out;
  for (const auto& line : option_lines(options)) {
    py::dict d;
    d["key"] = line.key;
    d["value"] = line.value;
    d["help"] = line.help;
    d["is_default"] = line.is_default;
    out.append(d);
  }
  return out;
}

void bind_core(py::module_& m);
void bind_model(py::module_& m);
void bind_io(py::module_& m);
void bind_scene(py::module_& m);
void bind_features(py::module_& m);
void bind_learning(py::module_& m);
void bind_prediction(py::module_& m);
void bind_evaluation(py::module_& m);
void bind_experiments(py::module_& m);

}  // namespace reachcast::python
