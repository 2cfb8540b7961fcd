// experiments: the evaluation protocols, returning their score rows.
#include "bindings.hpp"
#include "reachcast/experiments/experiment.hpp"

namespace reachcast::python {
namespace {

py::list score_rows(const std::vector<ScoreRow>& rows) {
  py::list out;
  for (const auto& r : rows) {
    py::dict d;
    d["method"] = r.method;
    d["replan"] = r.replan;
    d["motion"] = r.motion;
    d["run"] = r.run;
    d["dtw_task"] = r.scores.dtw_task;
    d["dtw_joints"] = r.scores.dtw_joints;
    d["sal_task"] = r.scores.sal_task;
    d["sal_joints"] = r.scores.sal_joints;
    d["sparc_task"] = r.scores.sparc_task;
    d["sparc_joints"] = r.scores.sparc_joints;
    d["status"] = r.status;
    d["seconds"] = r.seconds;
    out.append(d);
  }
  return out;
}

ExperimentOptions experiment_options(const std::string& profile, const py::object& options) {
  ExperimentOptions o = profile_options<ExperimentOptions>(profile);
  apply_options(&o, options);
  o.validate();
  return o;
}

constexpr const char* kOptionsDoc =
    " Writes its outputs to `output` (scores.csv, predictions, report.md; an existing folder "
    "needs options {\"force\": True}). `options` maps the keys of `reachcast options "
    "experiment` to values, applied over `profile`.";

}  // namespace

void bind_experiments(py::module_& m) {
  py::class_<ExperimentResult>(m, "ExperimentResult", "What an experiment produced.")
      .def_readonly("protocol", &ExperimentResult::protocol)
      .def_property_readonly(
          "rows", [](const ExperimentResult& r) { return score_rows(r.rows); },
          "One dict per row of scores.csv: method, replan, motion, run, dtw_task, dtw_joints, "
          "sal_task, sal_joints, sparc_task, sparc_joints, status, seconds.")
      .def_property_readonly("accuracy",
                             [](const ExperimentResult& r) {
                               py::list out;
                               for (const auto& a : r.accuracy) {
                                 py::dict d;
                                 d["method"] = a.method;
                                 d["prefix"] = a.prefix;
                                 d["correct"] = a.correct;
                                 d["total"] = a.total;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_readonly("warnings", &ExperimentResult::warnings)
      .def_readonly("learning", &ExperimentResult::learning)
      .def_readonly("failed_rows", &ExperimentResult::failed_rows)
      .def_readonly("seconds", &ExperimentResult::seconds);

  m.def(
      "run_generalization",
      [](const fs::path& train, const fs::path& test, const fs::path& output,
         const py::object& scene, const py::object& options, const std::string& profile,
         const HumanModel* model) {
        const ExperimentOptions o = experiment_options(profile, options);
        const std::string tr = train.string(), te = test.string(), out = output.string(),
                          sc = path_from(scene);
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return reading({tr, te, sc}, [&] { return run_generalization(tr, te, sc, hm, o, out); });
      },
      py::arg("train"), py::arg("test"), py::arg("output"), py::arg("scene") = py::none(),
      py::arg("options") = py::none(), py::arg("profile") = "default", py::arg("model") = nullptr,
      (std::string("Generalisation: train on the pairs of `train`, predict every motion of "
                   "`test`.") +
       kOptionsDoc)
          .c_str());
  m.def(
      "run_leave_one_out",
      [](const fs::path& data, const fs::path& scene, const fs::path& output,
         const std::string& region, const py::object& options, const std::string& profile,
         const HumanModel* model) {
        const ExperimentOptions o = experiment_options(profile, options);
        const std::string d = data.string(), sc = scene.string(), out = output.string();
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return reading({d, sc}, [&] { return run_leave_one_out(d, sc, region, hm, o, out); });
      },
      py::arg("data"), py::arg("scene"), py::arg("output"), py::arg("region") = "",
      py::arg("options") = py::none(), py::arg("profile") = "default", py::arg("model") = nullptr,
      (std::string("Leave-one-out: hold out the motions of one goal region of `data` (default: "
                   "the smallest with at least 2), train on the others.") +
       kOptionsDoc)
          .c_str());
  m.def(
      "merge_experiment",
      [](const std::vector<fs::path>& parts, const fs::path& output, bool force,
         const HumanModel* model) {
        std::vector<std::string> dirs;
        for (const auto& p : parts) dirs.push_back(p.string());
        const std::string out = output.string();
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return reading(dirs, [&] { return merge_experiment(dirs, hm, out, force); });
      },
      py::arg("parts"), py::arg("output"), py::arg("force") = false, py::arg("model") = nullptr,
      "Joins the output folders of every shard K/N of one run (options {\"shard\": \"K/N\"}) "
      "into the outputs of one unsharded run in `output` (as `reachcast experiment merge`).");
  m.def(
      "run_interference",
      [](const fs::path& train, const fs::path& test, const fs::path& output,
         const py::object& scene, double threshold, const py::object& options,
         const std::string& profile, const HumanModel* model) {
        const ExperimentOptions o = experiment_options(profile, options);
        const std::string tr = train.string(), te = test.string(), out = output.string(),
                          sc = path_from(scene);
        const HumanModel& hm = model_or_default(model);
        py::gil_scoped_release release;
        return reading({tr, te, sc},
                       [&] { return run_interference(tr, te, sc, threshold, hm, o, out); });
      },
      py::arg("train"), py::arg("test"), py::arg("output"), py::arg("scene") = py::none(),
      py::arg("threshold") = 0.3, py::arg("options") = py::none(), py::arg("profile") = "default",
      py::arg("model") = nullptr,
      (std::string("Interference: predict the motions of `test` in which the partner comes "
                   "within `threshold` m of the active hand.") +
       kOptionsDoc)
          .c_str());
}

}  // namespace reachcast::python
