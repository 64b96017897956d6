// A buffer that stays in the board's memory from the top that writes it to the tops that read it, so the
// readers get it without the link: the Jacobian records (the linearisation top writes them, the
// camera-blocks top reads them), W (camera blocks -> Y blocks) and Y (Y blocks -> right-hand side); each
// is 51 MB an LM step at 500 cameras and 200k observations in double.
//   - C-simulation: its words are this host array, the memory the tops' ports address.
//   - XRT: one buffer object of the session (xrt_runtime.cpp), allocated at first use in the bank of the
//     argument that uses it; a call gets its range as a sub-buffer.
// Without a host copy (the records) it is device-side only and host() is null through XRT: nothing reads
// it back. With one (W and Y, which the host also repacks for the S-tile and back-substitution calls),
// the writer's range is copied back into the host copy after its call (`written_and_copied`), the one
// crossing of the link those blocks make; the readers' ranges (`arg`) move nothing.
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

template <class Word>
class ResidentArray {
 public:
  ResidentArray() = default;
  ResidentArray(const DeviceOptions& options, std::size_t words, HostCopy copy = HostCopy::kNone)
      : words_(words),
        kept_(copy == HostCopy::kKept),
        host_(options.backend == Backend::kXrt && !kept_ ? 0 : words) {}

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
    a.resident_host_copy = kept_;
    return a;
  }
  // The same range as the output of a call that the host also reads: copied back after the call (a buffer
  // with a host copy only).
  TopArg written_and_copied(const char* name, std::size_t first, std::size_t count) {
    TopArg a = arg(name, first, count);
    a.read_back = kept_;
    return a;
  }

  void swap(ResidentArray& o) noexcept {
    std::swap(words_, o.words_);
    std::swap(kept_, o.kept_);
    host_.swap(o.host_);
    std::swap(id_, o.id_);
  }

 private:
  std::size_t words_ = 0;
  bool kept_ = false;
  std::vector<Word> host_;
  ResidentId id_;
};

}  // namespace lmhls::device
