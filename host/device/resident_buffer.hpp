// A buffer that stays in the board's memory from the top that writes it to the top that reads it, never
// crossing the link: the Jacobian records, which the linearisation top writes and the camera-blocks top
// reads (51 MB an LM step each way at 500 cameras and 200k observations in double, a third of what the
// link carried for those two tops).
//   - C-simulation: its words are this host array, the memory the tops' ports address.
//   - XRT: one buffer object of the session (xrt_runtime.cpp), allocated at first use in the bank of the
//     argument that uses it, device-side only; a call gets its range as a sub-buffer and nothing is synced.
//     The host has no copy (host() is null): what stays on the board is never read back.
// A call names a range of it with `arg` (TopArg::Kind::kResident); transfer_bytes counts none of it.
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

template <class Word>
class ResidentArray {
 public:
  ResidentArray() = default;
  ResidentArray(const DeviceOptions& options, std::size_t words)
      : words_(words), host_(options.backend == Backend::kXrt ? 0 : words) {}

  std::size_t size() const { return words_; }
  std::size_t bytes() const { return words_ * sizeof(Word); }
  // The words, where the host can see them (C-simulation); null through XRT.
  Word* host() { return host_.empty() ? nullptr : host_.data(); }
  const Word* host() const { return host_.empty() ? nullptr : host_.data(); }
  // Word `first` of the host copy (null through XRT).
  Word* host_at(std::size_t first) { return host_.empty() ? nullptr : host_.data() + first; }
  const Word* host_at(std::size_t first) const { return host_.empty() ? nullptr : host_.data() + first; }

  // Argument `name` of a call: words [first, first + count) of this buffer, read or written on the board.
  TopArg arg(const char* name, std::size_t first, std::size_t count) const {
    TopArg a{TopArg::Kind::kResident, name, const_cast<Word*>(host_at(first)), count * sizeof(Word)};
    a.resident = id_.value();
    a.resident_bytes = bytes();
    a.offset = first * sizeof(Word);
    return a;
  }

  void swap(ResidentArray& o) noexcept {
    std::swap(words_, o.words_);
    host_.swap(o.host_);
    std::swap(id_, o.id_);
  }

 private:
  std::size_t words_ = 0;
  std::vector<Word> host_;
  ResidentId id_;
};

}  // namespace lmhls::device
