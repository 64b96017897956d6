// Memory-aware step model: a step takes the longer of its compute schedule and the time its bytes need
// to arrive (a roofline per step).
//
// Derivation. A step moves B_b bytes over m_axi bundle b of W_b bits. A bundle carries at most one word
// per clock, so
//   port_cycles_b = ceil(B_b / (W_b / 8)).
// Every bundle shares the part's external memory. At peak bandwidth P bytes/s, sustained efficiency e
// (refresh, row misses and bus turnarounds of long sequential bursts) and kernel clock f,
//   dram_cycles = ceil(sum_b B_b * f / (e * P)).
// The step then takes
//   cycles = max(compute_cycles, max_b port_cycles_b, dram_cycles)
// and is bandwidth-bound when either memory term is the maximum. Data kept in on-chip buffers between
// steps moves no external bytes; its words count against the part's BRAM/URAM budget instead.
//
// A part is described by a struct with the members of Kc705Memory; pass it wherever a model takes
// `class Mem`.
#pragma once

namespace lmhls {

// KC705 (xc7k325tffg900-2): one 64-bit DDR3-1600 SODIMM channel, 1600 MT/s x 8 bytes = 12.8 GB/s peak
// (UG810, KC705 board user guide). 445 BRAM36 = 890 BRAM18 blocks of 18 Kib, no URAM (DS180, Kintex-7
// family overview). The 0.7 efficiency is an assumption for long sequential AXI bursts through the MIG
// controller, not a measurement; it is one constant so a user can replace it with their own figure.
struct Kc705Memory {
  static constexpr double kPeakBytesPerSecond = 12.8e9;
  static constexpr double kEfficiency = 0.7;
  static constexpr int kMaxAxiWordBits = 512;
  static constexpr long kBram18kBlocks = 890;
  static constexpr long kBram18kBits = 18 * 1024;
  static constexpr long kUramBlocks = 0;
  static constexpr long kUramBits = 288 * 1024;
};

// Clocks a bundle of `width_bits` needs to carry `bytes` at one word per clock.
constexpr long port_cycles(long bytes, int width_bits) {
  return bytes <= 0 ? 0 : (bytes * 8 + width_bits - 1) / width_bits;
}

// Clocks the external memory needs to deliver `bytes` at the part's sustained bandwidth.
template <class Mem>
constexpr long dram_cycles(long bytes, double clock_mhz) {
  return bytes <= 0 ? 0
                    : static_cast<long>(static_cast<double>(bytes) * clock_mhz * 1e6 /
                                            (Mem::kEfficiency * Mem::kPeakBytesPerSecond) +
                                        0.999999);
}

// BRAM18K blocks a buffer of `words` words of `word_bits` bits occupies when split into `banks`
// independently addressed banks (array partitioning): each bank rounds up to whole blocks.
constexpr long bram18k_blocks(long words, int word_bits, int banks) {
  return words <= 0 ? 0
                    : banks * ((((words + banks - 1) / banks) * word_bits + 18 * 1024 - 1) / (18 * 1024));
}

// One step's roofline: the compute schedule and the memory terms it is checked against.
struct StepRoofline {
  long compute_cycles;
  long port_cycles;  // the busiest bundle
  long dram_cycles;  // all bundles together against the external memory
  long cycles() const {
    long c = compute_cycles;
    if (port_cycles > c) c = port_cycles;
    if (dram_cycles > c) c = dram_cycles;
    return c;
  }
  bool bandwidth_bound() const { return cycles() > compute_cycles; }
};

}  // namespace lmhls
