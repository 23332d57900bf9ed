// The motion sources for Python (stewart.motion): earthquake records, sea states and vehicle
// cues fitted into the workspace by the station's own code (station/motion), as arrays.
#pragma once

#include <pybind11/pybind11.h>

namespace stewart::python {

void add_motion(pybind11::module_& m);

}  // namespace stewart::python
