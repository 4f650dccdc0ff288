// The herd Python module's entry point: `import herd` (python/herd/__init__.py loads _herd).
#include "py_herd.hpp"

PYBIND11_MODULE(_herd, m) {
  m.doc() = "herd agents in Python: join a run, answer each observation with a velocity";
  herd::py::bind_scenario(m);
  herd::py::bind_agent(m);
}
