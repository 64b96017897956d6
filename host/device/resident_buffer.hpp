// A buffer that stays in the board's memory from the top that writes it to the tops that read it, so the
// readers get it without the link: the Jacobian records (the linearisation top writes them, the
// camera-blocks top reads them), W (camera blocks -> Y blocks) and Y (Y blocks -> right-hand side); each
// is 51 MB an LM step at 500 cameras and 200k observations in double.
//   - C-simulation: its words are this host array, the memory the tops' ports address.
//   - XRT: one buffer object of the session (xrt_runtime.cpp), allocated at first use in the bank of the
//     argument that uses it; a call gets its range as a sub-buffer.
// Without a host copy (the records) it is device-side only and host() is null through XRT: nothing reads
// it back. With one (W and Y, which the host also repacks for the S-tile and back-substitution calls),
// the writer's range is copied back into the host copy after its call, the one crossing of the link those
// blocks make; the readers' ranges move nothing.
// When the board's memory cannot hold the problem's resident buffers beside the tops' other arrays
// (design_memory.hpp decides), the buffer is placed on the host instead: every call then sends what it
// reads and receives what it writes, as plain arguments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

// A process-unique name for a resident buffer, released (its board memory freed) when it goes.
class ResidentId {
 public:
  ResidentId();
  ~ResidentId();
  ResidentId(ResidentId&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  ResidentId& operator=(ResidentId&& o) noexcept {
    std::swap(id_, o.id_);
    return *this;
  }
  ResidentId(const ResidentId&) = delete;
  ResidentId& operator=(const ResidentId&) = delete;
  std::uint64_t value() const { return id_; }

 private:
  std::uint64_t id_;
};

enum class HostCopy { kNone, kKept };
enum class Placement { kBoard, kHost };

template <class Word>
class ResidentArray {
 public:
  ResidentArray() = default;
  ResidentArray(const DeviceOptions& options, std::size_t words, HostCopy copy, Placement placement)
      : words_(words),
        kept_(copy == HostCopy::kKept),
        on_board_(placement == Placement::kBoard),
        host_(options.backend == Backend::kXrt && !kept_ && on_board_ ? 0 : words) {}

  std::size_t size() const { return words_; }
  std::size_t bytes() const { return words_ * sizeof(Word); }
  // The words, where the host can see them (C-simulation); null through XRT.
  Word* host() { return host_.empty() ? nullptr : host_.data(); }
  const Word* host() const { return host_.empty() ? nullptr : host_.data(); }
  // Word `first` of the host copy (null through XRT).
  Word* host_at(std::size_t first) { return host_.empty() ? nullptr : host_.data() + first; }
  const Word* host_at(std::size_t first) const { return host_.empty() ? nullptr : host_.data() + first; }

  bool on_board() const { return on_board_; }

  // Argument `name` of a call that reads words [first, first + count) of this buffer.
  TopArg read(const char* name, std::size_t first, std::size_t count) const {
    if (!on_board_) return {TopArg::Kind::kIn, name, const_cast<Word*>(host_at(first)), count * sizeof(Word)};
    return range(name, first, count, false);
  }
  // Argument `name` of a call that writes them (copied back to the host copy, if the buffer has one).
  TopArg written(const char* name, std::size_t first, std::size_t count) {
    if (!on_board_) return {TopArg::Kind::kOut, name, host_at(first), count * sizeof(Word)};
    return range(name, first, count, kept_);
  }

  void swap(ResidentArray& o) noexcept {
    std::swap(words_, o.words_);
    std::swap(kept_, o.kept_);
    std::swap(on_board_, o.on_board_);
    host_.swap(o.host_);
    std::swap(id_, o.id_);
  }

 private:
  TopArg range(const char* name, std::size_t first, std::size_t count, bool read_back) const {
    TopArg a{TopArg::Kind::kResident, name, const_cast<Word*>(host_at(first)), count * sizeof(Word)};
    a.resident = id_.value();
    a.resident_bytes = bytes();
    a.offset = first * sizeof(Word);
    a.resident_host_copy = kept_;
    a.read_back = read_back;
    return a;
  }

  std::size_t words_ = 0;
  bool kept_ = false, on_board_ = true;
  std::vector<Word> host_;
  ResidentId id_;
};

}  // namespace lmhls::device
