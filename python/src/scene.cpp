// scene: the static obstacles of a scene JSON.
#include "bindings.hpp"

namespace reachcast::python {

Scene scene_from(const py::handle& value) {
  if (value.is_none()) return Scene();
  if (py::isinstance<Scene>(value)) return value.cast<Scene>();
  const std::string path = path_from(value);
  return reading({path}, [&] { return Scene::load(path); });
}

void bind_scene(py::module_& m) {
  py::class_<Scene>(m, "Scene", "Static obstacles (docs/formats.md, scene JSON).")
      .def_static(
          "load", [](const py::object& path) { return scene_from(path); }, py::arg("path"),
          "Reads a scene JSON.")
      .def_property_readonly("obstacle_names",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const auto& o : s.obstacles()) names.push_back(o.name);
                               return names;
                             })
      .def(
          "signed_distance",
          [](const Scene& s, const Array& point) {
            return s.signed_distance(columns_from(point, 3, "point").col(0));
          },
          py::arg("point"), "Smallest signed distance (m) from a point (3,) to the obstacles.");
}

}  // namespace reachcast::python
