// Large image buffers in transparent huge pages (Linux), for the image path's SIFT pyramids.
//
// Why. cv::SIFT doubles the image before it builds its Gaussian and difference-of-Gaussian pyramids, so a
// 6 MP photo becomes about 1.2 GB of float images, each written once right after it is allocated. Buffers
// that large come from fresh anonymous mappings (glibc's mmap threshold is at most 32 MiB), and with 4 KiB
// pages the kernel faults in and zeroes each one a page at a time: about 300 000 faults per image, a
// third of a 6 MP pair's CPU time (`perf`: clear_page and the fault path). Most Linux machines set
// transparent huge pages to `madvise` (/sys/kernel/mm/transparent_hugepage/enabled), so a mapping gets
// 2 MiB pages only when it asks for them: this allocator maps every buffer of at least kHugePageMinBytes
// itself and asks (madvise MADV_HUGEPAGE), 512 times fewer faults. Smaller buffers, and every buffer on a
// system without the call, go to OpenCV's own allocator. The contents and layout (rows, steps) of every
// Mat are what OpenCV's allocator gives; only where the bytes live changes.
#pragma once

#include <cstddef>

#include <opencv2/core.hpp>

namespace lmhls::image {

// Buffers from this size on are mapped in huge pages: one 2 MiB page, below which the page table cannot
// use one anyway.
constexpr std::size_t kHugePageMinBytes = std::size_t(2) << 20;

// cv::Mat's allocator with the large buffers in huge pages. Thread-safe (no state).
const cv::MatAllocator* huge_page_allocator();

// How many buffers huge_page_allocator() has mapped itself so far (for tests).
long huge_page_buffers_mapped();

// Makes huge_page_allocator() cv::Mat's default for the scope and restores the previous default after.
// cv::Mat's default allocator is one process-wide pointer: install it where one thread owns the process
// (the CLI, a benchmark), not around work that runs beside other threads' OpenCV calls. Buffers allocated
// meanwhile are freed by it whenever they are released (a Mat remembers its allocator).
class ScopedHugePageAllocator {
 public:
  ScopedHugePageAllocator();
  ~ScopedHugePageAllocator();
  ScopedHugePageAllocator(const ScopedHugePageAllocator&) = delete;
  ScopedHugePageAllocator& operator=(const ScopedHugePageAllocator&) = delete;

 private:
  cv::MatAllocator* previous_;
};

}  // namespace lmhls::image
