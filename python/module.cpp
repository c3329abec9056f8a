// The compiled part of the Python module `flexmem` (python/flexmem/__init__.py imports it): cases,
// triaxial/compare/verification runs and run folders (README.md, "Python"). Library errors arrive as
// flexmem.Error (a RuntimeError).
#include "core/error.hpp"
#include "python/bindings.hpp"

PYBIND11_MODULE(_flexmem, m) {
  namespace py = pybind11;
  m.doc() = "flexmem: DEM triaxial tests with a flexible membrane (bonded-ball, FEM or rigid lateral boundary)";
  m.attr("__version__") = FLEXMEM_VERSION;
  py::register_exception<flexmem::Error>(m, "Error", PyExc_RuntimeError);
  flexmem::python::bind_case(m);
  flexmem::python::bind_runs(m);
  flexmem::python::bind_run_folder(m);
  flexmem::python::bind_verification(m);
  flexmem::python::bind_studies(m);
  flexmem::python::bind_report(m);
}
