#include "host/image/prefaulted_allocator.hpp"

#include <atomic>
#include <map>
#include <mutex>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lmhls::image {
namespace {

#if defined(__linux__) && defined(MAP_POPULATE)
constexpr bool kPrefaulting = true;
#else
constexpr bool kPrefaulting = false;
#endif

std::atomic<long> g_mapped{0};

// Bytes of a dense buffer of `sizes` (innermost dimension last), as OpenCV's own allocator lays it out.
std::size_t dense_bytes(int dims, const int* sizes, int type) {
  std::size_t total = CV_ELEM_SIZE(type);
  for (int i = 0; i < dims; ++i) total *= static_cast<std::size_t>(sizes[i]);
  return total;
}

void* map_prefaulted(std::size_t bytes) {
#if defined(__linux__) && defined(MAP_POPULATE)
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  g_mapped.fetch_add(1, std::memory_order_relaxed);
  return p;
#else
  (void)bytes;
  return nullptr;
#endif
}

void unmap(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MAP_POPULATE)
  munmap(p, bytes);
#else
  (void)p;
  (void)bytes;
#endif
}

// Buffers released while a scope is installed, kept mapped for the next request of the same size: the next
// image of a batch (or of a benchmark's loop) builds a pyramid of the same level sizes and takes them back
// without a fault. The cached bytes stay below the high-water mark of the bytes live at once, so the process
// never holds more than twice what SIFT needed at its peak; emptied when the last scope ends.
class Pool {
 public:
  // The mapping and unmapping happen outside the lock: a MAP_POPULATE of a pyramid level takes milliseconds,
  // and the other image's SIFT allocates meanwhile.
  void* take(std::size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = free_.find(bytes);
      if (it != free_.end()) {
        void* p = it->second;
        free_.erase(it);
        cached_ -= bytes;
        note_live(bytes);
        return p;
      }
    }
    void* p = map_prefaulted(bytes);
    if (p == nullptr) return nullptr;
    std::lock_guard<std::mutex> lock(mutex_);
    note_live(bytes);
    return p;
  }

  void give_back(void* p, std::size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      live_ -= bytes;
      if (scopes_ > 0 && cached_ + bytes <= high_water_) {
        free_.emplace(bytes, p);
        cached_ += bytes;
        return;
      }
    }
    unmap(p, bytes);
  }

  void scope_opened() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++scopes_;
  }

  void scope_closed() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--scopes_ > 0) return;
    for (const auto& [bytes, p] : free_) unmap(p, bytes);
    free_.clear();
    cached_ = 0;
  }

  std::size_t cached_bytes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cached_;
  }

 private:
  void note_live(std::size_t bytes) {  // under the lock
    live_ += bytes;
    if (live_ > high_water_) high_water_ = live_;
  }

  std::mutex mutex_;
  std::multimap<std::size_t, void*> free_;
  std::size_t live_ = 0, cached_ = 0, high_water_ = 0;
  int scopes_ = 0;
};

Pool& pool() {
  static Pool p;
  return p;
}

class PrefaultedMatAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, std::size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    const std::size_t total = dense_bytes(dims, sizes, type);
    // A caller's own buffer, or a small one, is OpenCV's business as before (that allocator then also
    // frees it: a UMatData remembers the allocator that made it).
    if (kPrefaulting && data == nullptr && total >= kPrefaultMinBytes) {
      if (void* p = pool().take(total)) {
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
        return u;
      }
    }
    return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data, step, flags, usage);
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override { return u != nullptr; }

  // Only buffers this allocator mapped itself come here.
  void deallocate(cv::UMatData* u) const override {
    if (u == nullptr) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
    pool().give_back(u->origdata, u->size);
    delete u;
  }
};

PrefaultedMatAllocator& instance() {
  static PrefaultedMatAllocator a;
  return a;
}

}  // namespace

const cv::MatAllocator* prefaulted_allocator() { return &instance(); }

long prefaulted_buffers_mapped() { return g_mapped.load(std::memory_order_relaxed); }

std::size_t prefaulted_bytes_cached() { return pool().cached_bytes(); }

ScopedPrefaultedAllocator::ScopedPrefaultedAllocator() : previous_(cv::Mat::getDefaultAllocator()) {
  pool().scope_opened();
  cv::Mat::setDefaultAllocator(&instance());
}

ScopedPrefaultedAllocator::~ScopedPrefaultedAllocator() {
  cv::Mat::setDefaultAllocator(previous_);
  pool().scope_closed();
}

}  // namespace lmhls::image
