// numpy <-> host data for the Python module: checks of dtype and shape with one-line messages naming the
// argument, views of the caller's memory where the layout allows, and arrays that take over a host vector
// without copying (the vector moves into the capsule that owns the array's memory).
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "host/common/errors.hpp"

namespace lmhls::python {

namespace nb = nanobind;
using AnyArray = nb::ndarray<nb::ro, nb::device::cpu>;

// "float64", "uint8", ... as numpy names them.
std::string dtype_name(nb::dlpack::dtype dtype);
// "(480, 640, 3)"
std::string shape_string(const AnyArray& array);
// "float64 array of shape (480, 640)"
std::string describe(const AnyArray& array);

// The wrong-array error (lmhls.ArrayError: a ValueError and a TypeError, exit code of malformed input).
[[noreturn]] void array_error(const std::string& message);

bool is_float(const AnyArray& a);
bool is_integer(const AnyArray& a);

// Element (i, j) of a 2-D real array of any float dtype, as double; (i) of a 1-D one.
double real_at(const AnyArray& a, std::size_t i, std::size_t j);
long long integer_at(const AnyArray& a, std::size_t i);

// A (rows, cols) float32/float64 array, checked (`name` and `what` in the message, e.g. "x1", "(N, 2)
// pixel coordinates"), copied row-major into doubles. rows == -1: any row count.
std::vector<double> float_matrix(const AnyArray& a, long rows, std::size_t cols, const std::string& name,
                                 const std::string& what);
// A 1-D integer array of length n, copied into ints (range-checked against int).
std::vector<int> index_vector(const AnyArray& a, std::size_t n, const std::string& name);

// An owning numpy array over `values` (moved, not copied), shape as given (row-major).
template <class T>
nb::ndarray<nb::numpy, T> to_numpy(std::vector<T>&& values, std::initializer_list<std::size_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(owned->data(), shape, owner);
}

}  // namespace lmhls::python
