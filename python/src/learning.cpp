// learning: training pairs, feature weights and Goalset-PIIRL learning from folders.
#include "bindings.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"

namespace reachcast::python {

void bind_learning(py::module_& m) {
  py::class_<TrainingData>(m, "TrainingData",
                           "Training pairs and the joint limits predictions from them plan within.")
      .def_property_readonly("num_pairs", [](const TrainingData& t) { return t.pairs.size(); })
      .def_property_readonly("names",
                             [](const TrainingData& t) {
                               std::vector<std::string> names;
                               for (const auto& p : t.pairs) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly("limits_source",
                             [](const TrainingData& t) { return t.limits.source; });
  m.def(
      "load_training",
      [](const fs::path& recordings, const fs::path& partners, const py::object& limits,
         const HumanModel* model) {
        const std::string active = recordings.string(), partner = partners.string(),
                          limits_path = path_from(limits);
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return reading({active, partner, limits_path},
                       [&] { return load_training(active, partner, limits_path, hm); });
      },
      py::arg("recordings"), py::arg("partners"), py::arg("limits") = py::none(),
      py::arg("model") = nullptr,
      "The pairs of two folders (paired by frame-range prefix) and their joint limits (the file "
      "`limits`, else derived from the recordings).");

  py::class_<FeatureWeights>(m, "FeatureWeights", "Feature weights with their normalisation.")
      .def_readonly("weights", &FeatureWeights::weights, "Feature name -> weight.")
      .def_readonly("info", &FeatureWeights::info,
                    "Other members of the weights file: name -> JSON text.")
      .def_readonly("source", &FeatureWeights::source)
      .def(
          "save",
          [](const FeatureWeights& w, const fs::path& path) { save_weights(w, path.string()); },
          py::arg("path"), "Writes the weights file (JSON).");
  m.def(
      "load_weights",
      [](const fs::path& path) {
        return reading({path.string()}, [&] { return load_weights(path.string()); });
      },
      py::arg("path"), "Reads a weights file (reachcast learn).");

  py::class_<LearnResult>(m, "LearnResult", "Learned weights and how learning went.")
      .def_property_readonly("status", [](const LearnResult& r) { return to_string(r.status); })
      .def_property_readonly("usable", &LearnResult::usable)
      .def_readonly("message", &LearnResult::message)
      .def_readonly("warnings", &LearnResult::warnings)
      .def_readonly("weights", &LearnResult::weights)
      .def_readonly("regularizer", &LearnResult::regularizer)
      .def_readonly("num_pairs", &LearnResult::num_pairs)
      .def_readonly("num_demonstrations", &LearnResult::num_demonstrations)
      .def_readonly("num_used_demonstrations", &LearnResult::num_used_demonstrations)
      .def("brief_report", &LearnResult::brief_report)
      .def("__repr__",
           [](const LearnResult& r) { return "<reachcast.LearnResult " + r.brief_report() + ">"; });
  m.def(
      "learn",
      [](const fs::path& recordings, const fs::path& partners, const py::object& scene,
         const py::object& limits, bool online, const py::object& options,
         const std::string& profile, const HumanModel* model) {
        LearnOptions o = profile_options<LearnOptions>(profile);
        apply_options(&o, options);
        o.validate();
        const Scene s = scene_from(scene);
        const Scene* scene_ptr = scene.is_none() ? nullptr : &s;
        const std::string active = recordings.string(), partner = partners.string(),
                          limits_path = path_from(limits);
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return reading({active, partner, limits_path}, [&] {
          const TrainingData training = load_training(active, partner, limits_path, hm);
          LearnResult result = learn(hm, training, scene_ptr, o);
          if (online) {
            OnlineOptions fit;
            fit.threads = o.threads;
            store_online_model(fit_online_model(hm, training.pairs, scene_ptr, result.weights,
                                                training.limits, fit),
                               &result.weights);
          }
          return result;
        });
      },
      py::arg("recordings"), py::arg("partners"), py::arg("scene") = py::none(),
      py::arg("limits") = py::none(), py::arg("online") = false, py::arg("options") = py::none(),
      py::arg("profile") = "default", py::arg("model") = nullptr,
      "Goalset-PIIRL from the recordings of two folders (as `reachcast learn`; `online` as its "
      "--online: the weights also get the online model of OnlinePredictor): `options` maps "
      "the keys of `reachcast options learn` to values, applied over `profile` "
      "(\"default\" or \"original-2016\").");
}

}  // namespace reachcast::python
