// The parts of the lmhls._core extension, one per host area.
#pragma once

#include <nanobind/nanobind.h>

namespace lmhls::python {

void bind_refine(nanobind::module_& m);
void bind_images(nanobind::module_& m);
void bind_ba(nanobind::module_& m);

}  // namespace lmhls::python
