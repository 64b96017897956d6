// On-chip match storage of the RFM kernel and the packed words the tops read it from.
//
// Structure of arrays: one array per coordinate (x1, y1, x2, y2). In hardware each array is its own
// memory, so the loops over matches read the four coordinates of a match in one clock from four
// 2-port BRAMs (an array of [n][4] in one BRAM needs 4 reads per clock: II >= 2). In the
// C-simulation build the same layout lets the compiler load a SIMD vector of consecutive matches per
// coordinate. The arrays are padded to a whole number of accumulator blocks (kPadded) and the padding is
// zeroed at load, so the blocked fused pass (rfm_objective_stream.hpp) never reads uninitialised data.
//
// Packed words: the tops read the matches over one 512-bit m_axi bundle. A word is a struct of
// kMatchesPerWord matches of 4 scalars, 64 bytes: 4 matches of float, 2 of double. Vitis HLS aggregates a
// struct on the interface into one wide vector by default, first member at the LSB (UG1399, "Structs on
// the Interface", 2020.2 onwards), and float/double members need no padding, so a word is one AXI beat.
// Its bytes are those of matches[i][4] in row order, so a host buffer of n x 4 scalars, padded to a
// whole number of words, is already an array of words.
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

constexpr int kRfmMatchWordBytes = 64;  // 512-bit m_axi data word

template <class T>
struct alignas(kRfmMatchWordBytes) RfmMatchWord {
  static constexpr int kMatchesPerWord = kRfmMatchWordBytes / (4 * int(sizeof(T)));
  T m[kMatchesPerWord][4];  // x1 y1 x2 y2 per match, normalised coordinates
};

// Number of words that carry n matches.
template <class T>
constexpr int rfm_match_words(int n) {
  return (n + RfmMatchWord<T>::kMatchesPerWord - 1) / RfmMatchWord<T>::kMatchesPerWord;
}

constexpr int round_up_to(int n, int multiple) { return (n + multiple - 1) / multiple * multiple; }

template <class T, int MaxMatches, int Block>
struct RfmMatchBuffer {
  static constexpr int kBlock = Block;
  static constexpr int kPadded = round_up_to(MaxMatches, Block);
  alignas(64) T x1[kPadded];
  alignas(64) T y1[kPadded];
  alignas(64) T x2[kPadded];
  alignas(64) T y2[kPadded];

  void set(int i, const T& a, const T& b, const T& c, const T& d) {
    x1[i] = a;
    y1[i] = b;
    x2[i] = c;
    y2[i] = d;
  }
};

// Packs n rows of four coordinates (x1 y1 x2 y2, of any arithmetic type S) into the n_words words a top's
// m_axi port reads: rows in order, kMatchesPerWord per word, every slot past row n zero. The host side of
// load_match_words: the device layer (host/device) and the tops' testbenches send exactly this. Trip count:
// the deepest shipped match port, 1024 double matches at 2 per word.
template <class T, class S>
inline void pack_match_words(const S (*rows)[4], int n, RfmMatchWord<T>* words, int n_words) {
  constexpr int K = RfmMatchWord<T>::kMatchesPerWord;
PackMatchWords:
  for (int w = 0; w < n_words; ++w) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=512
  PackWordMatches:
    for (int k = 0; k < K; ++k) {
      const int i = w * K + k;
    PackMatchCoordinates:
      for (int c = 0; c < 4; ++c) words[w].m[k][c] = i < n ? static_cast<T>(rows[i][c]) : T(0);
    }
  }
}

// Loads n rows of matches[][4] (the host and test entry of the kernel); returns whether all are finite.
// Zeroes the padding up to the next block.
template <class T, int MaxMatches, int Block>
inline bool load_match_rows(const T matches[MaxMatches][4], int n, RfmMatchBuffer<T, MaxMatches, Block>& buf) {
  bool finite = true;
  const int padded = round_up_to(n, Block);
LoadMatchRows:
  for (int i = 0; i < padded; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=MaxMatches
#pragma HLS PIPELINE II=1
    const bool valid = i < n;
    const T a = valid ? matches[i][0] : T(0), b = valid ? matches[i][1] : T(0);
    const T c = valid ? matches[i][2] : T(0), d = valid ? matches[i][3] : T(0);
    finite = finite && hls_isfinite(a) && hls_isfinite(b) && hls_isfinite(c) && hls_isfinite(d);
    buf.set(i, a, b, c, d);
  }
  return finite;
}

// Loads n matches from packed 512-bit words, one word per clock (the tops' entry). The caller splits the
// buffer's arrays cyclically by kMatchesPerWord where it defines the buffer (rfm_lm_kernel_words), so a
// word's matches land in different banks in one clock. The loop over the words holding matches reads
// every word it visits (a burst; a read under a condition is not one, UG1399), and a second loop zeroes
// the padding up to the next block without reading.
template <class T, int MaxMatches, int Block>
inline bool load_match_words(const RfmMatchWord<T> words[rfm_match_words<T>(MaxMatches)], int n,
                             RfmMatchBuffer<T, MaxMatches, Block>& buf) {
  constexpr int K = RfmMatchWord<T>::kMatchesPerWord;
  constexpr int kMaxWords = rfm_match_words<T>(RfmMatchBuffer<T, MaxMatches, Block>::kPadded);
  constexpr int kMaxPadWords = Block / K;
  (void)kMaxWords;  // used by the trip-count pragmas only
  (void)kMaxPadWords;
  static_assert(RfmMatchBuffer<T, MaxMatches, Block>::kPadded % K == 0, "a block holds whole words");
  bool finite = true;
  const int n_words = rfm_match_words<T>(n);
  const int padded_words = round_up_to(n, Block) / K;
LoadMatches:
  for (int w = 0; w < n_words; ++w) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=kMaxWords
#pragma HLS PIPELINE II=1
    const RfmMatchWord<T> word = words[w];  // one 512-bit beat
  LoadWordMatches:
    for (int k = 0; k < K; ++k) {
#pragma HLS UNROLL
      const int i = w * K + k;
      const bool valid = i < n;
      const T a = valid ? word.m[k][0] : T(0), b = valid ? word.m[k][1] : T(0);
      const T c = valid ? word.m[k][2] : T(0), d = valid ? word.m[k][3] : T(0);
      finite = finite && hls_isfinite(a) && hls_isfinite(b) && hls_isfinite(c) && hls_isfinite(d);
      buf.set(i, a, b, c, d);
    }
  }
LoadPadding:
  for (int w = n_words; w < padded_words; ++w) {
#pragma HLS LOOP_TRIPCOUNT min=0 max=kMaxPadWords
#pragma HLS PIPELINE II=1
  LoadPaddingMatches:
    for (int k = 0; k < K; ++k) {
#pragma HLS UNROLL
      buf.set(w * K + k, T(0), T(0), T(0), T(0));
    }
  }
  return finite;
}

}  // namespace lmhls
