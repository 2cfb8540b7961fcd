// model: the human model and the forward kinematics of configurations.
#include "bindings.hpp"
#include "reachcast/model/kinematics.hpp"

namespace reachcast::python {

const HumanModel& model_or_default(const HumanModel* model) {
  if (model) return *model;
  static const HumanModel shipped = HumanModel::load_default();
  return shipped;
}

namespace {

/// Joint centres (3·kNumPoints × N) and palm quaternions (4 × N) of N × 23 configurations.
std::pair<Matrix, Matrix> kinematics(const Array& configurations, const HumanModel* model) {
  const Matrix q = columns_from(configurations, kNumDof, "configurations");
  const HumanModel& m = model_or_default(model);
  py::gil_scoped_release release;
  Matrix points, orientations;
  forward_kinematics_batch(m, q, &points, &orientations);
  return {points, orientations};
}

/// `array` without its frame axis if the input was one configuration.
py::object single_if(const Array& input, py::array_t<double> array) {
  if (input.ndim() == 1) return array[py::int_(0)];
  return array;
}

}  // namespace

void bind_model(py::module_& m) {
  m.attr("num_dof") = kNumDof;
  m.def(
      "dof_names",
      [] {
        std::vector<std::string> names;
        for (auto n : dof_names()) names.emplace_back(n);
        return names;
      },
      "Names of the 23 DoFs, the column order of every configuration array.");
  m.def(
      "point_names",
      [] {
        std::vector<std::string> names;
        for (auto n : point_names()) names.emplace_back(n);
        return names;
      },
      "Names of the joint centres of joint_centres(): pelvis, torso, shoulder, elbow, wrist, "
      "palm.");

  py::class_<HumanModel>(m, "HumanModel", "The 23-DoF human model, immutable once loaded.")
      .def_static(
          "load",
          [](const fs::path& path) {
            return reading({path.string()}, [&] { return HumanModel::load(path.string()); });
          },
          py::arg("path"), "Loads a URDF with the 23 planned joints.")
      .def_static("load_default", &HumanModel::load_default, "Loads the shipped model.")
      .def_static("default_urdf_path", &HumanModel::default_urdf_path,
                  "Path of the shipped model file.")
      .def_property_readonly("source", &HumanModel::source)
      .def_property_readonly(
          "resting_posture",
          [](const HumanModel& self) {
            const Configuration& q = self.resting_posture();
            return vector_of(std::vector<double>(q.data(), q.data() + kNumDof));
          },
          "The resting posture, a configuration (23,).")
      .def("dof_index", &HumanModel::dof_index, py::arg("name"));

  m.def(
      "joint_centres",
      [](const Array& configurations, const HumanModel* model) {
        const Matrix points = kinematics(configurations, model).first;
        return single_if(configurations, points_of(points, kNumPoints));
      },
      py::arg("configurations"), py::arg("model") = nullptr,
      "Joint centres (point_names()) of configurations (N, 23) as (N, 6, 3) in metres; of one "
      "configuration (23,) as (6, 3).");
  m.def(
      "palm_frame",
      [](const Array& configurations, const HumanModel* model) {
        const auto [points, orientations] = kinematics(configurations, model);
        const Matrix palm = points.bottomRows(3);
        return py::make_tuple(single_if(configurations, rows_of(palm)),
                              single_if(configurations, rows_of(orientations)));
      },
      py::arg("configurations"), py::arg("model") = nullptr,
      "Palm position (N, 3) and orientation as unit quaternions (N, 4), (w, x, y, z) with "
      "w >= 0, of configurations (N, 23); of one configuration (23,): (3,) and (4,).");
}

}  // namespace reachcast::python
