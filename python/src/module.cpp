// gouge._core: the compiled half of the Python package `gouge` (python/gouge/__init__.py).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "gouge/support/version.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "Compiled part of the gouge package; import gouge instead (docs/python.md).";
  m.attr("__version__") = gouge::version;
  m.attr("git_describe") = gouge::git_describe;
  gouge::python::bind_errors(m);
  gouge::python::bind_scene(m);
  gouge::python::bind_theory(m);
  gouge::python::bind_runs(m);
}
