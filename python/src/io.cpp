// io: recordings in the 50-column configuration format and the 12-column joint-centre format.
#include "bindings.hpp"
#include "reachcast/io/read_recording.hpp"

namespace reachcast::python {

Recording recording_from(const py::handle& value) {
  if (py::isinstance<Recording>(value)) return value.cast<Recording>();
  const std::string path = path_from(value);
  return reading({path}, [&] { return read_recording(path); });
}

namespace {

py::dict fit_residual(const FitResidual& fit) {
  py::dict d;
  d["fitted"] = fit.fitted;
  d["elbow_rms"] = fit.elbow_rms;
  d["elbow_max"] = fit.elbow_max;
  d["wrist_rms"] = fit.wrist_rms;
  d["wrist_max"] = fit.wrist_max;
  d["direction_rms"] = fit.direction_rms;
  d["direction_max"] = fit.direction_max;
  d["unconverged_frames"] = fit.unconverged_frames;
  return d;
}

/// Frame times: finite, from 0, strictly increasing, one per frame.
std::vector<double> frame_times(const Array& time, Index frames) {
  check_input(time.ndim() == 1 && time.shape(0) == frames, "time: ", time.size(),
              " values, expected one per frame (", frames, ")");
  std::vector<double> t(time.data(), time.data() + time.size());
  for (size_t f = 0; f < t.size(); ++f) {
    check_input(std::isfinite(t[f]) && (f == 0 ? t[f] == 0 : t[f] > t[f - 1]), "time[", f,
                "] = ", t[f], ": expected times from 0, strictly increasing");
  }
  return t;
}

}  // namespace

void bind_io(py::module_& m) {
  py::class_<Recording>(m, "Recording",
                        "A motion of the model: configurations (N, 23) at times (N,) from 0.")
      .def(py::init([](const Array& positions, const Array& time, const std::string& path) {
             Recording r;
             r.path = path;
             r.positions = columns_from(positions, kNumDof, "positions");
             r.time = frame_times(time, r.positions.cols());
             return r;
           }),
           py::arg("positions"), py::arg("time"), py::arg("path") = "",
           "A recording from configurations (N, 23) and times (N,), without repairs.")
      .def_readonly("path", &Recording::path)
      .def_property_readonly("time", [](const Recording& r) { return vector_of(r.time); })
      .def_property_readonly("positions", [](const Recording& r) { return rows_of(r.positions); })
      .def_property_readonly("num_frames", &Recording::num_frames)
      .def_property_readonly("duration", &Recording::duration)
      .def_property_readonly(
          "report", [](const Recording& r) { return r.report.summary(); },
          "What the reader found and repaired, one line.")
      .def_property_readonly(
          "fit", [](const Recording& r) { return fit_residual(r.report.fit); },
          "Residual of a joint-centre fit (all 0 unless fitted).")
      .def("__repr__", [](const Recording& r) {
        return "<reachcast.Recording " + r.path + ": " + std::to_string(r.num_frames()) +
               " frames>";
      });

  m.def(
      "read_recording",
      [](const fs::path& path) {
        return reading({path.string()}, [&] { return read_recording(path.string()); });
      },
      py::arg("path"),
      "Reads a recording as the command line does: a 50-column configuration CSV (unwrapped and "
      "repaired) or a 12-column joint-centre CSV at 100 Hz (fitted; residual in report).");
  m.def(
      "write_recording",
      [](const fs::path& path, const Array& positions, double dt) {
        Trajectory t;
        t.positions = columns_from(positions, kNumDof, "positions");
        t.dt = dt;
        write_configuration_csv(path.string(), t);
      },
      py::arg("path"), py::arg("positions"), py::arg("dt") = 0.01,
      "Writes configurations (N, 23) at a uniform time step dt (s) as a 50-column CSV.");

  py::class_<JointCentreRecording>(m, "JointCentreRecording",
                                   "Shoulder, elbow, wrist and hand-marker positions per frame.")
      .def(py::init([](const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                       double rate, const std::string& path) {
             check_input(points.ndim() == 3 && points.shape(1) == 4 && points.shape(2) == 3,
                         "points: expected an array of shape (N, 4, 3)");
             check_input(rate > 0 && std::isfinite(rate), "rate ", rate,
                         ": expected a positive number");
             JointCentreRecording r;
             r.path = path;
             r.rate = rate;
             r.points = Eigen::Map<const Matrix>(points.data(), 12, points.shape(0));
             for (Index f = 0; f < r.num_frames(); ++f) r.time.push_back(double(f) / rate);
             return r;
           }),
           py::arg("points"), py::arg("rate") = 100.0, py::arg("path") = "",
           "From points (N, 4, 3): shoulder, elbow, wrist, hand marker (m), at `rate` Hz.")
      .def_readonly("path", &JointCentreRecording::path)
      .def_readonly("rate", &JointCentreRecording::rate)
      .def_property_readonly("time",
                             [](const JointCentreRecording& r) { return vector_of(r.time); })
      .def_property_readonly(
          "points", [](const JointCentreRecording& r) { return points_of(r.points, 4); },
          "(N, 4, 3): shoulder, elbow, wrist, hand marker (m).")
      .def_property_readonly("num_frames", &JointCentreRecording::num_frames);

  m.def(
      "read_joint_centres",
      [](const fs::path& path, double rate) {
        return reading({path.string()}, [&] { return read_joint_centre_csv(path.string(), rate); });
      },
      py::arg("path"), py::arg("rate") = 100.0,
      "Reads a 12-column joint-centre CSV (the rate is not in the file).");
  m.def(
      "write_joint_centres",
      [](const fs::path& path, const JointCentreRecording& recording) {
        write_joint_centre_csv(path.string(), recording);
      },
      py::arg("path"), py::arg("recording"), "Writes a 12-column joint-centre CSV.");
  m.def(
      "fit_configurations",
      [](const JointCentreRecording& recording, const HumanModel* model) {
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return fit_configurations(recording, hm);
      },
      py::arg("recording"), py::arg("model") = nullptr,
      "Configurations fitted to joint centres (residual in Recording.fit).");
}

}  // namespace reachcast::python
