// The parts of the lmhls._core extension, one per host area.
#pragma once

#include <nanobind/nanobind.h>

#include <optional>

namespace lmhls::python {

void bind_refine(nanobind::module_& m);
void bind_images(nanobind::module_& m);
void bind_ba(nanobind::module_& m);

// Keyword arguments left None keep the CLI's defaults: assign_given(field1, argument1, field2, argument2, ...)
// sets each field whose argument was given.
inline void assign_given() {}
template <class Field, class Value, class... Rest>
void assign_given(Field& field, const std::optional<Value>& value, Rest&&... rest) {
  if (value) field = *value;
  assign_given(rest...);
}

}  // namespace lmhls::python
