// One call of a shipped top, as its ports see it: per argument of the extern "C" signature, in order,
// either a buffer (an m_axi port or an array in the register map) or a scalar register. The XRT backend
// moves exactly these bytes; the transfer model counts them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lmhls::device {

struct TopArg {
  // kResident: a range of a buffer that stays on the board between calls (resident_buffer.hpp), read or
  // written by the top and moved by no one.
  enum class Kind { kIn, kOut, kScalar, kResident };
  Kind kind;
  const char* name;  // the C argument's name in the top's signature
  void* data;        // buffer contents or the scalar's value (kResident: the host copy, null through XRT)
  std::size_t bytes; // buffer bytes moved (the words the top reads or writes), or sizeof the scalar
  // kResident: which buffer, its whole size, and where in it this argument's bytes start; whether the
  // buffer has a host copy, and whether this call's range is copied back into it (data) after the call.
  std::uint64_t resident = 0;
  std::size_t resident_bytes = 0, offset = 0;
  bool resident_host_copy = false, read_back = false;
};

struct TopCall {
  std::string top;           // extern "C" name = kernel name in an xclbin
  std::vector<TopArg> args;  // in signature order
  int status = 0;            // the top's return value (its status code)
};

// Bytes one call moves host -> board and board -> host (buffers only; scalars travel in the register map
// write that starts the call, counted in the launch overhead; resident buffers stay where they are).
struct TransferBytes {
  long to_device = 0, from_device = 0;
};
TransferBytes transfer_bytes(const TopCall& call);
inline TransferBytes& operator+=(TransferBytes& a, const TransferBytes& b) {
  a.to_device += b.to_device;
  a.from_device += b.from_device;
  return a;
}
inline bool operator==(const TransferBytes& a, const TransferBytes& b) {
  return a.to_device == b.to_device && a.from_device == b.from_device;
}

// The most any call of `plan` needs of one buffer (`size` of a call, in elements). A call moves only its
// own cameras, observations, points or terms, so the host holds each buffer at that size rather than at its
// port's depth: a small problem's one call is far below the depth (262144 observations), and the depth's
// buffers of all the tops were ten times the rest of the adjuster in a C-simulation run.
template <class Call, class Size>
std::size_t largest_call(const std::vector<Call>& plan, Size size) {
  std::size_t most = 0;
  for (const Call& c : plan) most = std::max(most, static_cast<std::size_t>(size(c)));
  return most;
}

// Bytes the host holds in `buffers` (vectors of any element type).
template <class... Vectors>
std::size_t buffer_bytes(const Vectors&... buffers) {
  return (std::size_t{0} + ... + (buffers.size() * sizeof(typename Vectors::value_type)));
}

}  // namespace lmhls::device
