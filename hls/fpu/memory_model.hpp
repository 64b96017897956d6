// Memory-aware step model: a step takes the longer of its compute schedule and the time its bytes need
// to arrive (a roofline per step).
//
// Derivation. A step moves B_b bytes over m_axi bundle b of W_b bits. A bundle carries at most one word
// per clock, so
//   port_cycles_b = ceil(B_b / (W_b / 8)).
// Every bundle shares the part's external memory. At peak bandwidth P bytes/s, sustained efficiency e
// (refresh, row misses and bus turnarounds of long sequential bursts) and kernel clock f,
//   dram_cycles = ceil(sum_b B_b * f / (e * P)).
// Gathers (one short burst per element at a data-dependent address) cannot use long bursts: each access
// moves whole DRAM bursts (kDramBurstBytes: a 64-bit DDR3 channel moves 8 beats x 8 bytes = 64 bytes per
// BL8 burst), and row misses cut the sustained rate to the gather efficiency e_g:
//   gather_dram_cycles = ceil(accesses * ceil(bytes_each / burst) * burst * f / (e_g * P)).
// A single-phase step then takes
//   cycles = max(compute_cycles, max_b port_cycles_b, dram_cycles)
// and is bandwidth-bound when either memory term is the maximum. A step made of phases that run one
// after the other (load a buffer, compute on it, store) takes the sum of its phases' maxima, which is at
// least the max of its summed terms (StepCost below keeps both). Data kept in on-chip buffers between
// steps moves no external bytes; its words count against the part's BRAM/URAM budget instead.
//
// Channels. A part's external memory is kMemoryChannels independent channels of kPeakBytesPerSecond /
// kMemoryChannels each (the KC705 one DDR3 channel, the U55C 32 HBM pseudo channels). The tops connect
// each m_axi bundle to one channel (the vendor scripts' connectivity file does so:
// scripts/vitis/connectivity_<part>.cfg), so a bundle moves at most one channel's bytes, and a phase of
// bundles b with channel time t_b = B_b f / (e P_ch) (gathers at e_g) takes
//   dram_cycles = max(max_b t_b, sum_b t_b / channels),
// the busiest channel, or all of them full when the phase has more bundles than channels. With one
// channel this is sum_b t_b, the formula above.
//
// A part is described by a struct with the members of Kc705Memory; pass it wherever a model takes
// `class Mem`. The shipped tops' own loop rates (memory_paced_ii in the kernels) are paced for the KC705,
// the seed's board; on another part they are the same tops, compiled for it.
#pragma once

namespace lmhls {

// The m_axi options every shipped top declares, on every part (the same pragmas; the model prices them):
// - kAxiLatency 64: clocks from a burst request to its first word. Vitis HLS schedules an m_axi access
//   that many clocks ahead of its use only when told: the option's default is 64 in the Vitis kernel flow
//   but 0 in the Vivado IP flow (UG1399, the table of flow defaults), where a data-dependent read then
//   waits a whole round trip. The tops therefore declare latency= on every m_axi port (the generated
//   pragmas, static_assert-ed against this constant), so both flows schedule what the model prices.
// - kAxiReadOutstanding 16, kAxiReadBurst 16: read requests in flight per port and words per burst on the
//   sequential streams (the tool's defaults, declared explicitly). 16 bursts of 16 words per 64 clocks
//   carry 4 words per clock, above the one word per clock a port moves, so they never bind.
// - kAxiGatherOutstanding 64: read requests in flight on a gather port (one short burst per element). A
//   gather loop at II clocks per access keeps kAxiLatency / II requests in flight, so its II is at least
//   ceil(kAxiLatency / outstanding) (axi_gather_ii below): 64 lets the S-tile engine take a W block every
//   clock (the tool's default of 16 would bound every variant at II 4). Its read buffer holds outstanding
//   x burst words: 64 x 4 words of 512 bits in double, with the burst cut to one W block (15 BRAM18K of
//   512 x 36, bram18k_fifo_blocks below);
// - kAxiWriteOutstanding 16, kAxiWriteBurst 16: write requests in flight and words per burst of an output
//   port (the tool's defaults, declared explicitly on the S-tile tops' S port), sized into its buffer.
struct ShippedTopsAxi {
  static constexpr int kAxiLatency = 64;
  static constexpr int kAxiReadOutstanding = 16;
  static constexpr int kAxiReadBurst = 16;
  static constexpr int kAxiGatherOutstanding = 64;
  static constexpr int kAxiWriteOutstanding = 16;
  static constexpr int kAxiWriteBurst = 16;
  static constexpr int kMaxAxiWordBits = 512;
};

// KC705 (xc7k325tffg900-2): one 64-bit DDR3-1600 SODIMM channel, 1600 MT/s x 8 bytes = 12.8 GB/s peak
// (UG810, KC705 board user guide). 445 BRAM36 = 890 BRAM18 blocks of 18 Kib, no URAM, 840 DSP48E1 slices
// (DS180, Kintex-7 family overview). Assumptions, not measurements (one constant each, so a user can put in their own):
// - kEfficiency 0.7: long sequential AXI bursts through the MIG controller;
// - kGatherEfficiency 0.35: independent bursts of 1..4 DRAM bursts at data-dependent addresses, most of
//   them row misses (half the sequential figure).
struct Kc705Memory : ShippedTopsAxi {
  static constexpr const char* kName = "kc705";  // --part
  static constexpr const char* kBoard = "KC705";
  static constexpr const char* kPart = "xc7k325tffg900-2";  // LMHLS_HLS_PART, the vendor scripts' default
  static constexpr const char* kMemoryKind = "DDR3-1600 x64";
  static constexpr double kPeakBytesPerSecond = 12.8e9;
  static constexpr int kMemoryChannels = 1;
  static constexpr double kEfficiency = 0.7;
  static constexpr double kGatherEfficiency = 0.35;
  static constexpr int kDramBurstBytes = 64;
  static constexpr long kBram18kBlocks = 890;
  static constexpr long kBram18kBits = 18 * 1024;
  static constexpr long kUramBlocks = 0;
  static constexpr long kUramBits = 288 * 1024;
  static constexpr int kDsp48Slices = 840;  // DSP48E1 (DS180)
  static constexpr long kExternalMemoryBytes = 1L << 30;  // the 1 GB DDR3 SODIMM (UG810)
  // Where the buffers kept on the board between tops may lie (host/device/design_memory.hpp): the records
  // (both), W and Y each anywhere in the one bank.
  static constexpr long kRecordsRangeBytes = kExternalMemoryBytes;
  static constexpr long kWRangeBytes = kExternalMemoryBytes;
  static constexpr long kYRangeBytes = kExternalMemoryBytes;
  // Host link (the board's PCIe edge connector, UG810: Gen2 x8). 5 GT/s per lane with 8b/10b coding is
  // 4 GB/s per direction. Assumptions: kHostLinkEfficiency 0.75 (packet headers at 256-byte payloads
  // cost about 10 %, DMA descriptors and read-request round trips the rest); kCallOverheadSeconds 25 us,
  // one kernel start and completion seen by the host (register writes, completion poll or interrupt).
  static constexpr const char* kHostLink = "PCIe Gen2 x8";
  static constexpr double kHostLinkBytesPerSecond = 4.0e9;
  static constexpr double kHostLinkEfficiency = 0.75;
  static constexpr double kCallOverheadSeconds = 25e-6;
};

// Alveo U55C (xcu55c-fsvh2892-2L-e), the board the XRT device layer deploys to. HBM2: 16 GB in 32 pseudo
// channels (PCs) of 512 MB, 14.375 GB/s each, 460 GB/s together; every one of the 32 HBM AXI ports reaches
// every PC through the HBM switch (UG1393, "HBM Configuration and Use"; DS978, the U55C data sheet). The
// device holds 9024 DSP48E2, 2016 BRAM36 (4032 BRAM18K) and 960 URAM of 288 Kib (DS978). Assumptions, one
// constant each:
// - the budgets below are the device's less 10 %: the platform's static region (the shell: host DMA, HBM
//   subsystem, card management) occupies part of the device, and `platforminfo` on the installed platform
//   reports what is left to kernels; put its figures here when they are known;
// - kEfficiency 0.85 per PC for long bursts (refresh and read/write turnarounds), above the KC705's 0.7
//   because a PC serves one bundle's stream alone where the KC705's one channel interleaves every
//   bundle's (row misses between streams); kGatherEfficiency half of it, as for the KC705;
// - kDramBurstBytes 32: a PC is 64 bits wide at burst length 4;
// - the m_axi options are the tops' (ShippedTopsAxi); kAxiLatency 64 is assumed to cover the HBM switch's
//   extra clocks between the kernel and a PC in another quarter of the stack;
// - a bundle linked to one PC (every bundle but the resident buffers') uses its own HBM AXI port; a bundle
//   linked to a range (the resident buffers: HBM[0:7], [8:11], [12:15]) reaches the PCs outside its
//   port's group of four through the switch's lateral links, which the model takes at the full per-PC rate;
// - the host link: the card's PCIe Gen3 x16 edge, 8 GT/s per lane with 128b/130b coding, 15.75 GB/s per
//   direction, at the KC705's efficiency and per-call overhead (the same XRT calls, the same packets);
// - the clock: the tops keep their 5 ns target (the FPU latencies of fpu_traits.hpp): clock=5ns in each
//   top's hls_config_u55c.cfg, and kernel_frequency=0:200 in the link configuration (make_connectivity.py).
struct AlveoU55cMemory : ShippedTopsAxi {
  static constexpr const char* kName = "u55c";
  static constexpr const char* kBoard = "Alveo U55C";
  static constexpr const char* kPart = "xcu55c-fsvh2892-2L-e";
  static constexpr const char* kMemoryKind = "HBM2, 32 pseudo channels";
  static constexpr double kPeakBytesPerSecond = 460e9;
  static constexpr int kMemoryChannels = 32;
  static constexpr double kEfficiency = 0.85;
  static constexpr double kGatherEfficiency = 0.425;
  static constexpr int kDramBurstBytes = 32;
  static constexpr long kBram18kBlocks = 4032 * 9 / 10;
  static constexpr long kBram18kBits = 18 * 1024;
  static constexpr long kUramBlocks = 960 * 9 / 10;
  static constexpr long kUramBits = 288 * 1024;
  static constexpr int kDsp48Slices = 9024 * 9 / 10;
  static constexpr long kExternalMemoryBytes = 16L << 30;
  // The pseudo-channel ranges the link configuration gives the buffers kept on the board
  // (scripts/vitis/make_connectivity.py: HBM[0:7], HBM[8:11], HBM[12:15] of 512 MiB each).
  static constexpr long kRecordsRangeBytes = 8L << 29;
  static constexpr long kWRangeBytes = 4L << 29;
  static constexpr long kYRangeBytes = 4L << 29;
  static constexpr const char* kHostLink = "PCIe Gen3 x16";
  static constexpr double kHostLinkBytesPerSecond = 8e9 * 16 * 128 / 130 / 8;
  static constexpr double kHostLinkEfficiency = Kc705Memory::kHostLinkEfficiency;
  static constexpr double kCallOverheadSeconds = Kc705Memory::kCallOverheadSeconds;
};

// Bytes per second of one memory channel at its peak.
template <class Mem>
constexpr double channel_bytes_per_second() {
  return Mem::kPeakBytesPerSecond / Mem::kMemoryChannels;
}

// The widest m_axi word the tops use: 512 bits, 16 floats or 8 doubles, aligned to its size. A struct of
// one array is an aggregate: Vitis HLS keeps a struct on the interface aggregated into one wide word,
// members in declaration order from the LSB (UG1399, "Structs on the Interface"); ap_uint<512> or
// hls::vector would do the same, but they need the vendor headers, and this type compiles everywhere.
template <class T>
struct alignas(64) AxiWord512 {
  static constexpr int kLanes = 64 / static_cast<int>(sizeof(T));
  T v[kLanes];
};

// The first N scalars of the Words consecutive words at p (a block stored from a word boundary, as
// pack_blocks lays it out), each scalar to a place fixed at compile time: both loops unroll, so a pipelined
// caller reads Words words per trip.
template <class T, int N, int Words>
inline void unpack_words(const AxiWord512<T>* p, T out[N]) {
#pragma HLS INLINE
  constexpr int kLanes = AxiWord512<T>::kLanes;
UnpackWords:
  for (int q = 0; q < Words; ++q) {
#pragma HLS UNROLL
    const AxiWord512<T> word = p[q];
  UnpackWordLanes:
    for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
      if (q * kLanes + l < N) out[q * kLanes + l] = word.v[l];
    }
  }
}

// The inverse: the N scalars of in to the Words consecutive words at p, padding lanes 0, each scalar from
// a place fixed at compile time (a pipelined caller writes Words words per trip).
template <class T, int N, int Words>
inline void pack_words(const T in[N], AxiWord512<T>* p) {
#pragma HLS INLINE
  constexpr int kLanes = AxiWord512<T>::kLanes;
PackWords:
  for (int q = 0; q < Words; ++q) {
#pragma HLS UNROLL
    AxiWord512<T> word;
  PackWordLanes:
    for (int l = 0; l < kLanes; ++l) {
#pragma HLS UNROLL
      word.v[l] = q * kLanes + l < N ? in[q * kLanes + l] : T(0);
    }
    p[q] = word;
  }
}

// Fewest clocks per access a gather loop can sustain: kAxiLatency / kAxiGatherOutstanding requests
// complete per clock at most (Little's law), whatever II the loop asks for.
template <class Mem>
constexpr int axi_gather_ii(int requested_ii) {
  return requested_ii * Mem::kAxiGatherOutstanding >= Mem::kAxiLatency
             ? requested_ii
             : (Mem::kAxiLatency + Mem::kAxiGatherOutstanding - 1) / Mem::kAxiGatherOutstanding;
}

// The II a loop paced by the external memory takes at no cost in time. A trip needs at least `min_ii`
// clocks (its busiest bundle's words), and DRAM needs
//   t = stream_bytes f / (e P) + gathered_bytes f / (e_g P)
// clocks for a trip's bytes (long bursts, and whole-DRAM-burst gathers as gather_bytes counts them). Any
// II up to t leaves the loop at DRAM's rate, and sharing each operator II ways divides its DSP48 by II,
// so the loop takes the largest multiple of min_ii within t (min_ii when t < 2 min_ii): a multiple, so every
// bundle moves its words on the same clocks of each trip. On a part of several channels t is that of one
// channel carrying the whole trip (an upper bound: the kernels call it for the KC705 only).
template <class Mem>
constexpr int memory_paced_ii(int min_ii, double clock_mhz, long stream_bytes, long gathered_bytes) {
  const double t = (static_cast<double>(stream_bytes) / Mem::kEfficiency +
                    static_cast<double>(gathered_bytes) / Mem::kGatherEfficiency) *
                   clock_mhz * 1e6 / channel_bytes_per_second<Mem>();
  const int shares = static_cast<int>(t / min_ii);
  return shares > 1 ? shares * min_ii : min_ii;
}

// Words of `lanes` scalars a block of `scalars` scalars occupies when every block starts on a word
// (the tail of the last word is padding).
constexpr int words_per_block(int scalars, int lanes) { return (scalars + lanes - 1) / lanes; }

// Clocks a bundle of `width_bits` needs to carry `bytes` at one word per clock.
constexpr long port_cycles(long bytes, int width_bits) {
  return bytes <= 0 ? 0 : (bytes * 8 + width_bits - 1) / width_bits;
}

// Sustained bytes per kernel clock of one memory channel at efficiency `eff` (the whole memory of a
// one-channel part).
template <class Mem>
constexpr double dram_bytes_per_clock(double clock_mhz, double eff) {
  return eff * channel_bytes_per_second<Mem>() / (clock_mhz * 1e6);
}

// Clocks the external memory needs to deliver `bytes` of long sequential bursts over one bundle (so one
// channel: on a part of several, a step whose bytes come over several bundles is priced by PhaseTraffic).
template <class Mem>
constexpr long dram_cycles(long bytes, double clock_mhz) {
  return bytes <= 0 ? 0
                    : static_cast<long>(static_cast<double>(bytes) * clock_mhz * 1e6 /
                                            (Mem::kEfficiency * channel_bytes_per_second<Mem>()) +
                                        0.999999);
}

// Bytes the external memory moves for `accesses` gathers of `bytes_each` bytes each (whole DRAM bursts).
template <class Mem>
constexpr long gather_bytes(long accesses, long bytes_each) {
  return accesses <= 0 || bytes_each <= 0
             ? 0
             : accesses * ((bytes_each + Mem::kDramBurstBytes - 1) / Mem::kDramBurstBytes) * Mem::kDramBurstBytes;
}

// Clocks the external memory needs for `accesses` gathers of `bytes_each` bytes each.
template <class Mem>
constexpr long gather_dram_cycles(long accesses, long bytes_each, double clock_mhz) {
  return accesses <= 0 || bytes_each <= 0
             ? 0
             : static_cast<long>(static_cast<double>(gather_bytes<Mem>(accesses, bytes_each)) * clock_mhz * 1e6 /
                                     (Mem::kGatherEfficiency * channel_bytes_per_second<Mem>()) +
                                 0.999999);
}

// BRAM18K blocks a buffer of `words` words of `word_bits` bits occupies when split into `banks`
// independently addressed banks (array partitioning): each bank rounds up to whole blocks.
constexpr long bram18k_blocks(long words, int word_bits, int banks) {
  return words <= 0 ? 0
                    : banks * ((((words + banks - 1) / banks) * word_bits + 18 * 1024 - 1) / (18 * 1024));
}

// BRAM18K blocks of a FIFO `depth` words deep and `bits` wide: the cheapest of the RAMB18 aspect ratios
// (UG473: 512 x 36 in simple dual port, 1K x 18, 2K x 9, 4K x 4, 8K x 2, 16K x 1), blocks side by side for
// the width and stacked for the depth. A wide, shallow FIFO is set by its width: 256 x 512 bits takes 15
// blocks, not the 8 its bits alone would fill.
constexpr long bram18k_fifo_blocks(long depth, int bits) {
  const int widths[6] = {36, 18, 9, 4, 2, 1};
  long best = 0;
  for (int k = 0; k < 6; ++k) {
    const long d = 512L << k, w = widths[k];
    const long blocks = ((bits + w - 1) / w) * ((depth + d - 1) / d);
    if (k == 0 || blocks < best) best = blocks;
  }
  return depth <= 0 || bits <= 0 ? 0 : best;
}

// The buffer an m_axi port's options imply (UG1399, "Controlling AXI4 Burst Behavior": num_read_outstanding
// x max_read_burst_length words of internal storage, and the same for writes), in BRAM18K.
constexpr long axi_port_buffer_bram18k(int outstanding, int burst_words, int bits) {
  return bram18k_fifo_blocks(static_cast<long>(outstanding) * burst_words, bits);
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

// A step's modeled cost: the summed terms of its roofline, the cycles the step's own model gives (the
// roofline's max for one phase, the sum of the phases' maxima for a phased step), the external bytes it
// moves and the on-chip buffer it needs.
struct StepCost {
  long compute_cycles;
  long port_cycles;
  long dram_cycles;
  long cycles;
  long bytes;     // external memory traffic (sequential + gathered, whole bursts for gathers)
  long bram18k;   // BRAM18K blocks of the step's on-chip buffers
  bool bandwidth_bound() const { return cycles > compute_cycles; }
};

inline StepCost step_cost(const StepRoofline& r, long bytes, long bram18k) {
  StepCost c;
  c.compute_cycles = r.compute_cycles;
  c.port_cycles = r.port_cycles;
  c.dram_cycles = r.dram_cycles;
  c.cycles = r.cycles();
  c.bytes = bytes;
  c.bram18k = bram18k;
  return c;
}

}  // namespace lmhls
