// The board a design is priced for and deployed to: the seed's KC705 or an Alveo U55C. The part's numbers
// live in hls/fpu/memory_model.hpp (Kc705Memory, AlveoU55cMemory), where the cycle models read them as a
// template parameter; this is their run-time face for the host (--part, the reports) and the dispatch from
// one to the other.
#pragma once

#include <string>
#include <utility>

#include "hls/fpu/memory_model.hpp"

namespace lmhls::device {

enum class Part { kKc705, kU55c };
// A part's bit in the mask of parts a shipped top belongs to (hls/tops/shipped_tops.txt's parts column, as
// the generated table writes it: kc705 1, u55c 2).
constexpr unsigned part_mask(Part p) { return 1u << static_cast<int>(p); }

// What the host reports and budgets against: the fields of a Mem struct of memory_model.hpp.
struct PartSpec {
  const char* name;    // --part
  const char* board;
  const char* part;    // the FPGA part the vendor scripts target
  const char* memory;  // kind of external memory
  double peak_bytes_per_second;
  int memory_channels;
  double efficiency, gather_efficiency;
  int dsp48;
  long bram18k, uram;
  long external_bytes;
  long records_range_bytes, w_range_bytes, y_range_bytes;  // where the resident buffers may lie
  const char* host_link;
  double host_link_bytes_per_second, host_link_efficiency, call_overhead_s;
};

template <class Mem>
constexpr PartSpec part_spec_of() {
  return PartSpec{Mem::kName,          Mem::kBoard,           Mem::kPart,
                  Mem::kMemoryKind,    Mem::kPeakBytesPerSecond, Mem::kMemoryChannels,
                  Mem::kEfficiency,    Mem::kGatherEfficiency, Mem::kDsp48Slices,
                  Mem::kBram18kBlocks, Mem::kUramBlocks,      Mem::kExternalMemoryBytes,
                  Mem::kRecordsRangeBytes, Mem::kWRangeBytes,   Mem::kYRangeBytes,
                  Mem::kHostLink,      Mem::kHostLinkBytesPerSecond, Mem::kHostLinkEfficiency,
                  Mem::kCallOverheadSeconds};
}

PartSpec part_spec(Part p);
const char* part_name(Part p);
// "kc705" | "u55c"; anything else is a usage error naming the flag and the value.
Part parse_part(const std::string& text);

// Seconds to move `bytes` over the part's host link in one direction, at its sustained rate.
inline double host_link_seconds(const PartSpec& s, long bytes) {
  return static_cast<double>(bytes) / (s.host_link_bytes_per_second * s.host_link_efficiency);
}

// Calls f with the part's Mem struct (a value of that type), so a template instantiated per part runs for
// the part chosen at run time.
template <class F>
decltype(auto) with_part_memory(Part p, F&& f) {
  if (p == Part::kU55c) return std::forward<F>(f)(AlveoU55cMemory{});
  return std::forward<F>(f)(Kc705Memory{});
}

}  // namespace lmhls::device
