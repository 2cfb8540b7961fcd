// core: array conversions, option values and the option listings of the three option structs.
#include <cstring>

#include "bindings.hpp"
#include "reachcast/experiments/experiment.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"

namespace reachcast::python {

Matrix columns_from(const Array& array, Index rows, const char* what) {
  const bool one = array.ndim() == 1;
  if (!((one && array.shape(0) == rows) || (array.ndim() == 2 && array.shape(1) == rows))) {
    std::string shape;
    for (py::ssize_t i = 0; i < array.ndim(); ++i) {
      shape.append(i > 0 ? ", " : "").append(std::to_string(array.shape(i)));
    }
    throw InputError(detail::concat(what, ": an array of shape (", shape, "), expected (N, ", rows,
                                    ") or (", rows, ",)"));
  }
  const Index n = one ? 1 : array.shape(0);
  Matrix out = Eigen::Map<const Matrix>(array.data(), rows, n);
  check_input(out.allFinite(), what, ": non-finite values, expected finite numbers");
  return out;
}

py::array_t<double> rows_of(const Matrix& matrix) {
  py::array_t<double> out({matrix.cols(), matrix.rows()});
  if (matrix.size() > 0) {
    std::memcpy(out.mutable_data(), matrix.data(), sizeof(double) * size_t(matrix.size()));
  }
  return out;
}

py::array_t<double> points_of(const Matrix& points, Index num_points) {
  py::array_t<double> out({points.cols(), num_points, Index(3)});
  if (points.size() > 0) {
    std::memcpy(out.mutable_data(), points.data(), sizeof(double) * size_t(points.size()));
  }
  return out;
}

py::array_t<double> vector_of(const std::vector<double>& values) {
  py::array_t<double> out(py::ssize_t(values.size()));
  if (!values.empty())
    std::memcpy(out.mutable_data(), values.data(), sizeof(double) * values.size());
  return out;
}

std::string path_from(const py::handle& value) {
  if (value.is_none()) return {};
  return py::module_::import("os").attr("fspath")(value).cast<std::string>();
}

std::string option_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  const py::object object = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(object, "__index__")) return py::str(py::int_(object));
  // repr of a Python float is the shortest text that reads back to the same double.
  if (py::hasattr(object, "__float__")) return py::repr(py::float_(object));
  std::string out;
  if (py::isinstance<py::dict>(value)) {
    for (const auto& [k, v] : value.cast<py::dict>()) {
      out.append(out.empty() ? "" : ",").append(py::str(k)).append("=").append(option_text(v));
    }
    return out;
  }
  check_option(py::isinstance<py::sequence>(value), "option value ",
               excerpt(py::repr(value).cast<std::string>()),
               ": expected a bool, number, str, list or dict");
  for (const auto& item : value.cast<py::sequence>()) {
    out.append(out.empty() ? "" : ",").append(option_text(item));
  }
  return out;
}

void bind_core(py::module_& m) {
  m.def(
      "options",
      [](const std::string& command, const std::string& profile) {
        const Profile p = parse_enum<Profile>(profile, "profile");
        if (command == "predict") return option_list(options_for<PredictOptions>(p));
        if (command == "learn") return option_list(options_for<LearnOptions>(p));
        if (command == "stream") return option_list(options_for<OnlineOptions>(p));
        check_option(command == "experiment", "options: '", excerpt(command),
                     "' is not a command with options, expected predict, learn, stream or "
                     "experiment");
        return option_list(options_for<ExperimentOptions>(p));
      },
      py::arg("command"), py::arg("profile") = "default",
      "The option keys of predict, learn, stream (OnlinePredictor) or experiment (the keys of "
      "their "
      "`options` dicts): a "
      "list of {key, value, help, is_default}, values of `profile` (as `reachcast options`).");
}

}  // namespace reachcast::python
