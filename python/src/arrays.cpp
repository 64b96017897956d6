#include "arrays.hpp"

#include <limits>
#include <sstream>

namespace lmhls::python {

std::string dtype_name(nb::dlpack::dtype d) {
  using C = nb::dlpack::dtype_code;
  std::string base;
  switch (static_cast<C>(d.code)) {
    case C::Int: base = "int"; break;
    case C::UInt: base = "uint"; break;
    case C::Float: base = "float"; break;
    case C::Complex: base = "complex"; break;
    case C::Bool: return "bool";
    default: base = "dtype" + std::to_string(d.code) + "_"; break;
  }
  return base + std::to_string(d.bits);
}

std::string shape_string(const AnyArray& a) {
  std::ostringstream s;
  s << "(";
  for (std::size_t k = 0; k < a.ndim(); ++k) s << (k ? ", " : "") << a.shape(k);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

std::string describe(const AnyArray& a) { return dtype_name(a.dtype()) + " array of shape " + shape_string(a); }

void array_error(const std::string& message) {
  nb::object cls = nb::module_::import_("lmhls.errors").attr("ArrayError");
  PyErr_SetString(cls.ptr(), message.c_str());
  throw nb::python_error();
}

bool is_float(const AnyArray& a) {
  return a.dtype().code == static_cast<uint8_t>(nb::dlpack::dtype_code::Float) && (a.dtype().bits == 32 || a.dtype().bits == 64) &&
         a.dtype().lanes == 1;
}

bool is_integer(const AnyArray& a) {
  using C = nb::dlpack::dtype_code;
  const auto code = static_cast<C>(a.dtype().code);
  return (code == C::Int || code == C::UInt) && a.dtype().lanes == 1 &&
         (a.dtype().bits == 8 || a.dtype().bits == 16 || a.dtype().bits == 32 || a.dtype().bits == 64);
}

namespace {
const unsigned char* element(const AnyArray& a, std::size_t i, std::size_t j) {
  const auto* base = static_cast<const unsigned char*>(a.data());
  const std::size_t item = a.dtype().bits / 8;
  std::int64_t offset = std::int64_t(i) * a.stride(0);
  if (a.ndim() > 1) offset += std::int64_t(j) * a.stride(1);
  return base + offset * std::int64_t(item);
}
}  // namespace

double real_at(const AnyArray& a, std::size_t i, std::size_t j) {
  const unsigned char* p = element(a, i, j);
  return a.dtype().bits == 64 ? *reinterpret_cast<const double*>(p) : double(*reinterpret_cast<const float*>(p));
}

long long integer_at(const AnyArray& a, std::size_t i) {
  const unsigned char* p = element(a, i, 0);
  const bool u = a.dtype().code == static_cast<uint8_t>(nb::dlpack::dtype_code::UInt);
  switch (a.dtype().bits) {
    case 8: return u ? (long long)*p : (long long)*reinterpret_cast<const int8_t*>(p);
    case 16: return u ? (long long)*reinterpret_cast<const uint16_t*>(p) : (long long)*reinterpret_cast<const int16_t*>(p);
    case 32: return u ? (long long)*reinterpret_cast<const uint32_t*>(p) : (long long)*reinterpret_cast<const int32_t*>(p);
    default: {
      if (u) {
        const uint64_t v = *reinterpret_cast<const uint64_t*>(p);
        return v > uint64_t(std::numeric_limits<long long>::max()) ? std::numeric_limits<long long>::max() : (long long)v;
      }
      return (long long)*reinterpret_cast<const int64_t*>(p);
    }
  }
}

std::vector<double> float_matrix(const AnyArray& a, long rows, std::size_t cols, const std::string& name,
                                 const std::string& what) {
  const std::string want = name + ": expected a float64 (or float32) array of shape " + what + ", got ";
  if (!is_float(a)) array_error(want + describe(a));
  if (a.ndim() != 2 || a.shape(1) != cols || (rows >= 0 && a.shape(0) != std::size_t(rows)))
    array_error(want + describe(a));
  const std::size_t n = a.shape(0);
  std::vector<double> out(n * cols);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < cols; ++j) out[i * cols + j] = real_at(a, i, j);
  return out;
}

std::vector<int> index_vector(const AnyArray& a, std::size_t n, const std::string& name) {
  const std::string want = name + ": expected an integer array of shape (" + std::to_string(n) + ",), got ";
  if (!is_integer(a) || a.ndim() != 1 || a.shape(0) != n) array_error(want + describe(a));
  std::vector<int> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long long v = integer_at(a, i);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(ExitCode::kInputMalformed, name + "[" + std::to_string(i) + "]: index " + std::to_string(v) + " out of range");
    out[i] = int(v);
  }
  return out;
}

}  // namespace lmhls::python
