// exodyn's Python module (_exodyn): the library (bind_library.cpp), the simulator, the
// signals, exosim's configs and batches (bind_sim.cpp). The package exodyn (python/exodyn)
// re-exports it with the parts written in Python (exceptions, the trajectory, to_pandas).
#include "common.hpp"

namespace nb = nanobind;

NB_MODULE(_exodyn, m) {
  m.doc() = "exodyn: equations of motion of spatial rod systems with variable-length links "
            "(the compiled part of the package exodyn)";
  m.attr("__version__") = EXODYN_VERSION_STRING;
  exodyn_py::fastnp::init();  // NumPy's C-API table, when NumPy is importable
  nb::exception<exodyn_py::SingularError>(m, "SingularError", PyExc_ValueError);
  exodyn_py::bindLibrary(m);
  exodyn_py::bindSimulation(m);
  exodyn_py::bindSweep(m);
}
