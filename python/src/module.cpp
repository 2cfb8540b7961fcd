// The extension module reachcast._reachcast; python/reachcast/__init__.py re-exports it.
#include "bindings.hpp"

PYBIND11_MODULE(_reachcast, m) {
  namespace rp = reachcast::python;
  m.doc() = "reachcast: learn how people reach from recorded motion and predict reaching motions";
  m.attr("__version__") = REACHCAST_VERSION;
  // Input errors carry the command line's one-line messages.
  rp::py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const rp::MissingFile& e) {
      PyErr_SetString(PyExc_FileNotFoundError, e.what());
    } catch (const reachcast::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  rp::bind_core(m);
  rp::bind_model(m);
  rp::bind_io(m);
  rp::bind_scene(m);
  rp::bind_features(m);
  rp::bind_learning(m);
  rp::bind_prediction(m);
  rp::bind_evaluation(m);
  rp::bind_experiments(m);
}
