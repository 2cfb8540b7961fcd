// prediction: the registry of methods and the prediction of recorded reaches.
#include <memory>

#include "bindings.hpp"
#include "reachcast/pipeline.hpp"
#include "reachcast/prediction/online.hpp"
#include "reachcast/prediction/registry.hpp"
#include "reachcast/prediction/stream.hpp"

namespace reachcast::python {
namespace {

/// An online predictor with what it refers to (model, scene) kept alive beside it.
struct PyOnlinePredictor {
  const HumanModel* model = nullptr;
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<OnlinePredictor> predictor;
};

Configuration configuration_from(const Array& values, const char* what) {
  const Matrix m = columns_from(values, kNumDof, what);
  check_input(m.cols() == 1, what, ": ", m.cols(), " configurations, expected one of ", kNumDof,
              " values");
  return m.col(0);
}

void bind_online(py::module_& m) {
  py::class_<GoalForecast>(m, "GoalForecast", "One candidate goal of an online update.")
      .def_readonly("name", &GoalForecast::name)
      .def_property_readonly("position",
                             [](const GoalForecast& g) {
                               return vector_of({g.position.x(), g.position.y(), g.position.z()});
                             })
      .def_readonly("probability", &GoalForecast::probability)
      .def_readonly("delta", &GoalForecast::delta, "C*(now -> g) - C*(start -> g).")
      .def_readonly("arrival_time", &GoalForecast::arrival_time,
                    "Predicted end of the reach (s, recording time).")
      .def_readonly("status", &GoalForecast::status, "The plan's status, or why there is none.")
      .def_readonly("reported", &GoalForecast::reported,
                    "The remainder is filled (the most likely goal and those at least "
                    "report_probability likely).")
      .def_property_readonly(
          "positions", [](const GoalForecast& g) { return rows_of(g.remainder.positions); },
          "Remainder configurations (N, 23) from the last observed frame; empty if not reported.")
      .def_property_readonly(
          "palm", [](const GoalForecast& g) { return rows_of(g.palm); },
          "Palm positions (N, 3) of the remainder.")
      .def_property_readonly(
          "dt", [](const GoalForecast& g) { return g.remainder.dt; },
          "Time between the remainder's waypoints (s); waypoint 0 is the last observed frame.")
      .def("__repr__", [](const GoalForecast& g) {
        return "<reachcast.GoalForecast " + g.name + " p=" + std::to_string(g.probability) + ">";
      });

  py::class_<OnlineUpdate>(m, "OnlineUpdate", "One update of the online predictor.")
      .def_readonly("time", &OnlineUpdate::time, "Recording time of the last frame (s).")
      .def_readonly("frames", &OnlineUpdate::frames)
      .def_readonly("goals", &OnlineUpdate::goals)
      .def_property_readonly(
          "most_likely",
          [](const OnlineUpdate& u) -> py::object {
            if (u.most_likely < 0) return py::none();
            return py::str(u.goals[size_t(u.most_likely)].name);
          },
          "Name of the most likely goal (None without frames).")
      .def_property_readonly(
          "probabilities",
          [](const OnlineUpdate& u) {
            std::vector<double> p;
            for (const auto& g : u.goals) p.push_back(g.probability);
            return vector_of(p);
          },
          "The posterior, in goal order.")
      .def_readonly("status", &OnlineUpdate::status, "ok, no_frames or no_plan.")
      .def_property_readonly("latency_ms",
                             [](const OnlineUpdate& u) { return u.latency_seconds * 1e3; })
      .def("to_json", &update_json, "The JSON object `reachcast stream` writes for this update.")
      .def("brief_report", &OnlineUpdate::brief_report)
      .def("__repr__", [](const OnlineUpdate& u) {
        return "<reachcast.OnlineUpdate " + u.brief_report() + ">";
      });

  py::class_<PyOnlinePredictor>(
      m, "OnlinePredictor",
      "Online prediction of a reach as it happens (as `reachcast stream`): observe() each frame, "
      "update() when update_due(); one instance per stream.")
      .def(py::init([](const py::object& weights, const py::object& scene, const py::object& goals,
                       const py::object& limits, const py::object& options,
                       const HumanModel* model) {
             PyOnlinePredictor p;
             p.model = &model_or_default(model);
             FeatureWeights w;
             if (py::isinstance<FeatureWeights>(weights)) {
               w = weights.cast<FeatureWeights>();
             } else {
               const std::string path = path_from(weights);
               w = reading({path}, [&] { return load_weights(path); });
             }
             OnlineModel online;
             const bool stored = online_model_from_weights(w, &online);
             if (!goals.is_none()) {
               const std::string path = path_from(goals);
               online.goals = reading({path}, [&] { return load_goals(path); });
             }
             check_input(stored || !goals.is_none(), w.source.empty() ? "weights" : w.source,
                         ": online: missing, expected the online model (learn with "
                         "online=True) or candidate goals with goals=FILE");
             if (online.prior.size() != Index(online.goals.size())) online.prior.resize(0);
             const std::string limits_path = path_from(limits);
             const JointLimits joint_limits =
                 reading({limits_path}, [&] { return resolve_limits(limits_path, &w); });
             p.scene = std::make_shared<const Scene>(scene_from(scene));
             OnlineOptions o;
             apply_options(&o, options);
             o.validate();
             p.predictor = std::make_unique<OnlinePredictor>(*p.model, w, p.scene.get(), online,
                                                             joint_limits, o);
             return p;
           }),
           py::arg("weights"), py::arg("scene") = py::none(), py::arg("goals") = py::none(),
           py::arg("limits") = py::none(), py::arg("options") = py::none(),
           py::arg("model") = nullptr,
           "`weights` (FeatureWeights or a path) with an online model (learn(..., online=True)), "
           "or candidate goals from `goals` (a goals JSON path); `limits` a joint-limits file "
           "(default: the weights', else the shipped T-RO limits); `options` maps the keys of "
           "`reachcast options stream` to values.")
      .def(
          "observe",
          [](PyOnlinePredictor& p, double time, const Array& active, const py::object& partner) {
            const Configuration q = configuration_from(active, "active");
            if (partner.is_none()) {
              p.predictor->observe(time, q);
            } else {
              const Configuration other = configuration_from(partner.cast<Array>(), "partner");
              p.predictor->observe(time, q, &other);
            }
          },
          py::arg("time"), py::arg("active"), py::arg("partner") = py::none(),
          "Adds a frame: recording time (s, increasing), the active person's configuration (23 "
          "values in dof_names() order) and optionally the partner's.")
      .def(
          "update_due", [](const PyOnlinePredictor& p) { return p.predictor->update_due(); },
          "True at the first frame and whenever update_period has passed.")
      .def(
          "update",
          [](PyOnlinePredictor& p, std::optional<double> remaining) {
            py::gil_scoped_release release;
            return p.predictor->update(remaining);
          },
          py::arg("remaining") = py::none(),
          "The goal posterior and the remainders from the frames so far; `remaining` (s) replaces "
          "the duration model's estimate.")
      .def(
          "reset", [](PyOnlinePredictor& p) { p.predictor->reset(); },
          "Forgets every frame and plan (a new reach).")
      .def_property_readonly("frames",
                             [](const PyOnlinePredictor& p) { return p.predictor->frames(); })
      .def_property_readonly("goal_names", [](const PyOnlinePredictor& p) {
        std::vector<std::string> names;
        for (const auto& g : p.predictor->online().goals) names.push_back(g.name);
        return names;
      });
}

}  // namespace

void bind_prediction(py::module_& m) {
  bind_online(m);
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
