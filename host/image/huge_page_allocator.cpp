#include "host/image/huge_page_allocator.hpp"

#include <atomic>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lmhls::image {
namespace {

std::atomic<long> g_mapped{0};

// Bytes of a dense buffer of `sizes` (innermost dimension last), as OpenCV's own allocator lays it out.
std::size_t dense_bytes(int dims, const int* sizes, int type) {
  std::size_t total = CV_ELEM_SIZE(type);
  for (int i = 0; i < dims; ++i) total *= static_cast<std::size_t>(sizes[i]);
  return total;
}

class HugePageMatAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, std::size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    const std::size_t total = dense_bytes(dims, sizes, type);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // A caller's own buffer, or a small one, is OpenCV's business as before (that allocator then also
    // frees it: a UMatData remembers the allocator that made it).
    if (data == nullptr && total >= kHugePageMinBytes) {
      void* p = mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p != MAP_FAILED) {
        (void)madvise(p, total, MADV_HUGEPAGE);  // a refusal (THP off) leaves 4 KiB pages: still correct
        if (step) {
          std::size_t s = CV_ELEM_SIZE(type);
          for (int i = dims - 1; i >= 0; --i) {
            step[i] = s;
            s *= static_cast<std::size_t>(sizes[i]);
          }
        }
        cv::UMatData* u = new cv::UMatData(this);
        u->data = u->origdata = static_cast<uchar*>(p);
        u->size = total;
        g_mapped.fetch_add(1, std::memory_order_relaxed);
        return u;
      }
    }
#endif
    (void)total;
    return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data, step, flags, usage);
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override { return u != nullptr; }

  // Only buffers this allocator mapped itself come here.
  void deallocate(cv::UMatData* u) const override {
    if (u == nullptr) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    munmap(u->origdata, u->size);
#endif
    delete u;
  }
};

HugePageMatAllocator& instance() {
  static HugePageMatAllocator a;
  return a;
}

}  // namespace

const cv::MatAllocator* huge_page_allocator() { return &instance(); }

long huge_page_buffers_mapped() { return g_mapped.load(std::memory_order_relaxed); }

ScopedHugePageAllocator::ScopedHugePageAllocator() : previous_(cv::Mat::getDefaultAllocator()) {
  cv::Mat::setDefaultAllocator(&instance());
}

ScopedHugePageAllocator::~ScopedHugePageAllocator() { cv::Mat::setDefaultAllocator(previous_); }

}  // namespace lmhls::image
