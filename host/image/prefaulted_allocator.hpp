// Large image buffers mapped and faulted in at once (Linux), for the image path's SIFT pyramids.
//
// Why. cv::SIFT doubles the image before it builds its Gaussian and difference-of-Gaussian pyramids, so a
// 2048 px image (the size policy, image_io.hpp) becomes about 0.6 GB of float images, each written once right
// after it is allocated. Buffers that large come from fresh anonymous mappings (glibc's mmap threshold is at
// most 32 MiB), and the kernel then faults in and zeroes each one a page at a time as SIFT first writes it:
// one trap per 4 KiB page, about 150 000 per image, and on a virtual machine each of them may also be a
// fault of the host. This allocator maps every buffer of at least kPrefaultMinBytes itself with
// MAP_POPULATE, so the kernel backs the whole buffer in one call before SIFT touches it. On the 2-core
// virtual machine of this project's measurements, a 6 MP pair (fountain-P11) took 0.79 s of system time
// against 2.3 s with 2 MiB transparent huge pages faulted on demand (the allocator's previous form) and 1.5 s
// with huge pages populated in one call (MADV_POPULATE_WRITE): there, huge pages cost more to back than they
// save (`farm-bench -n 9`, docs/refine_images.md). Smaller buffers, and every buffer on a system without
// MAP_POPULATE, go to OpenCV's own allocator. The contents and layout (rows, steps) of every Mat are what
// OpenCV's allocator gives; only when the pages are backed changes.
#pragma once

#include <cstddef>

#include <opencv2/core.hpp>

namespace lmhls::image {

// Buffers from this size on are prefaulted; smaller ones stay with OpenCV's allocator (mostly glibc's heap,
// whose memory is reused without new faults).
constexpr std::size_t kPrefaultMinBytes = std::size_t(2) << 20;

// cv::Mat's allocator with the large buffers prefaulted. Thread-safe (one mutex around the pool below).
const cv::MatAllocator* prefaulted_allocator();

// How many buffers prefaulted_allocator() has mapped itself so far, and the bytes of released ones it holds
// for reuse now (for tests).
long prefaulted_buffers_mapped();
std::size_t prefaulted_bytes_cached();

// Released buffers are kept while a scope is open and handed out again for a request of the same size: the
// next image of a batch builds a pyramid of the same level sizes, and takes its pages back without faults.
// They are bounded by the high-water mark of the bytes live at once (so the process holds at most twice
// SIFT's peak) and unmapped when the last scope closes.
//
// Makes prefaulted_allocator() cv::Mat's default for the scope and restores the previous default after.
// cv::Mat's default allocator is one process-wide pointer: install it where one thread owns the process
// (the CLI, a benchmark), not around work that runs beside other threads' OpenCV calls. Buffers allocated
// meanwhile are freed by it whenever they are released (a Mat remembers its allocator).
class ScopedPrefaultedAllocator {
 public:
  ScopedPrefaultedAllocator();
  ~ScopedPrefaultedAllocator();
  ScopedPrefaultedAllocator(const ScopedPrefaultedAllocator&) = delete;
  ScopedPrefaultedAllocator& operator=(const ScopedPrefaultedAllocator&) = delete;

 private:
  cv::MatAllocator* previous_;
};

}  // namespace lmhls::image
