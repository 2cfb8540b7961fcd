// prediction: the registry of methods and the prediction of recorded reaches.
#include "bindings.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/registry.hpp"

namespace reachcast::python {

void bind_prediction(py::module_& m) {
  m.def(
      "methods",
      [] {
        py::list out;
        for (const auto& e : predictors().entries()) {
          py::dict d;
          d["name"] = e.name;
          d["help"] = e.help;
          d["learns"] = e.learns;
          d["can_replan"] = e.can_replan;
          out.append(d);
        }
        return out;
      },
      "Every registered prediction method: {name, help, learns, can_replan} (a name ending in "
      "-P is a family, e.g. gmm-gmr-30).");
  m.def("default_methods", &default_methods, "The methods of the default comparison.");

  py::class_<Prediction>(m, "Prediction", "A predicted reach and how it went.")
      .def_property_readonly(
          "positions", [](const Prediction& p) { return rows_of(p.trajectory.positions); },
          "Configurations (N, 23); row 0 is the start.")
      .def_property_readonly("dt", [](const Prediction& p) { return p.trajectory.dt; })
      .def_property_readonly("time",
                             [](const Prediction& p) {
                               std::vector<double> t(size_t(p.trajectory.num_waypoints()));
                               for (size_t i = 0; i < t.size(); ++i)
                                 t[i] = double(i) * p.trajectory.dt;
                               return vector_of(t);
                             })
      .def_readonly("status", &Prediction::status, "\"ok\" for a usable prediction.")
      .def_property_readonly("usable", &Prediction::usable)
      .def_readonly("message", &Prediction::message)
      .def_readonly("goal_error", &Prediction::goal_error, "Palm distance from the goal (m).")
      .def_readonly("recognised", &Prediction::recognised)
      .def_readonly("plans", &Prediction::plans)
      .def_readonly("iterations", &Prediction::iterations)
      .def_readonly("seconds", &Prediction::seconds)
      .def("brief_report", &Prediction::brief_report)
      .def(
          "save",
          [](const Prediction& p, const fs::path& path) {
            write_configuration_csv(path.string(), p.trajectory);
          },
          py::arg("path"), "Writes the predicted motion as a 50-column CSV.")
      .def("__repr__",
           [](const Prediction& p) { return "<reachcast.Prediction " + p.brief_report() + ">"; });

  m.def(
      "predict",
      [](const py::object& recording, const py::object& partner, const py::object& scene,
         const std::string& method, const py::object& weights, const py::object& limits,
         const py::object& training, bool replan, std::uint64_t seed, const py::object& options,
         const std::string& profile, const HumanModel* model) {
        PredictOptions o = profile_options<PredictOptions>(profile);
        o.method = method;
        o.replan = replan;
        o.seed = seed;
        apply_options(&o, options);
        o.validate();
        const HumanModel& hm = model_or_default(model);
        PredictInputs inputs;
        if (py::isinstance<FeatureWeights>(weights)) {
          inputs.weights = std::make_shared<const FeatureWeights>(weights.cast<FeatureWeights>());
        } else if (!weights.is_none()) {
          const std::string path = path_from(weights);
          inputs.weights = std::make_shared<const FeatureWeights>(
              reading({path}, [&] { return load_weights(path); }));
        }
        const std::string limits_path = path_from(limits);
        const JointLimits joint_limits = reading(
            {limits_path}, [&] { return resolve_limits(limits_path, inputs.weights.get()); });
        TrainingData data;
        if (py::isinstance<TrainingData>(training)) {
          data = training.cast<TrainingData>();
        } else if (!training.is_none()) {
          const std::string dir = path_from(training);
          data = reading({dir, dir + "/human_one", dir + "/human_two"}, [&] {
            return load_training(dir + "/human_one", dir + "/human_two", "", hm);
          });
        }
        if (!training.is_none()) inputs.training = &data.pairs;
        const Recording active = recording_from(recording);
        Recording other;
        if (!partner.is_none()) other = recording_from(partner);
        const Scene s = scene_from(scene);
        py::gil_scoped_release release;
        const RecordedReach reach =
            recorded_reach(hm, active, partner.is_none() ? nullptr : &other, &s, joint_limits);
        return predict(hm, reach.request, o, inputs);
      },
      py::arg("recording"), py::arg("partner") = py::none(), py::arg("scene") = py::none(),
      py::arg("method") = "ioc", py::arg("weights") = py::none(), py::arg("limits") = py::none(),
      py::arg("training") = py::none(), py::arg("replan") = false, py::arg("seed") = 1,
      py::arg("options") = py::none(), py::arg("profile") = "default", py::arg("model") = nullptr,
      "Predicts a recorded reach from its first frame to its final palm position over its "
      "duration (as `reachcast predict`) with a registered method. `weights` (FeatureWeights or "
      "a path) for the learned methods; `limits` a joint-limits file (default: the weights', "
      "else the shipped T-RO limits); `training` a folder of pairs or TrainingData for the "
      "data-driven methods; `options` maps the keys of `reachcast options predict` to values, "
      "applied over `profile` after method, replan and seed.");
}

}  // namespace reachcast::python
