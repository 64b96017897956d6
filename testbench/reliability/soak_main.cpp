// Soak of the library API in one process: R refinements (refine_fundamental after the 8-point estimate)
// and B bundle adjustments, with resident memory (RSS, /proc/self/statm) and the heap in use (glibc
// mallinfo2) sampled as it goes. After a warm-up (the first 10 % of each phase: allocator arenas, OpenCV /
// Eigen statics, the largest problem sizes seen once), both must stay flat: their growth from the end of
// the warm-up to the end of the phase is printed and checked against bounds.
//
// The bounds, and why: every call allocates and frees the same transient buffers (the kernel's match copy
// is 4096 x 4 values, 128 kB; BA's blocks scale with the problem), so a correct run returns the heap to
// the same level after each call. The heap-in-use bound (64 kB) is below what a leak of 8 bytes per
// refinement over 9000 refinements would leave (72 kB), or 1 kB per bundle adjustment over 90 (90 kB).
// RSS also carries allocator fragmentation and page-granular noise, so its bound is wider: 2 MiB, still
// below a leak of 256 bytes per refinement (2.3 MB) or 24 kB per adjustment.
//
//   lmhls_soak [REFINEMENTS [BUNDLE_ADJUSTMENTS]]     defaults 10000 and 100 (scripts/soak.sh)
// Exit 0 when every call behaved (status as expected) and memory stayed within the bounds, else 1.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/common/errors.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"

namespace {

// Under AddressSanitizer freed memory sits in a quarantine on purpose and mallinfo2 sees nothing of ASan's
// allocator, so the memory figures mean nothing there: the bounds are not applied, and LeakSanitizer
// checks the same run for leaks at exit instead.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kBoundsApply = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kBoundsApply = false;
#else
constexpr bool kBoundsApply = true;
#endif
#else
constexpr bool kBoundsApply = true;
#endif

constexpr double kHeapBound = 64 * 1024.0;
constexpr double kRssBound = 2 * 1024 * 1024.0;

double rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return double(resident) * double(::sysconf(_SC_PAGESIZE));
}
double heap_bytes() { return double(mallinfo2().uordblks); }

struct Phase {
  const char* name;
  int total;
  double rss0 = 0, heap0 = 0, rss_max = 0, heap_max = 0, rss_end = 0, heap_end = 0;
  int failures = 0;
  void sample(int done) {
    const double r = rss_bytes(), h = heap_bytes();
    if (done == std::max(1, total / 10)) {
      rss0 = rss_max = r;
      heap0 = heap_max = h;
    } else if (done > total / 10) {
      rss_max = std::max(rss_max, r);
      heap_max = std::max(heap_max, h);
    }
    rss_end = r;
    heap_end = h;
  }
  bool report() const {
    const double drss = rss_max - rss0, dheap = heap_max - heap0;
    const bool ok = failures == 0 && (!kBoundsApply || (dheap <= kHeapBound && drss <= kRssBound));
    std::printf("%-14s %6d calls, %d unexpected; after warm-up: RSS %.1f MiB, growth to max %+.0f kB (bound %.0f kB);"
                " heap in use %.2f MiB, growth to max %+.1f kB (bound %.0f kB) %s\n",
                name, total, failures, rss0 / 1048576, drss / 1024, kRssBound / 1024, heap0 / 1048576, dheap / 1024,
                kHeapBound / 1024, ok ? "OK" : "FAIL");
    return ok;
  }
};

}  // namespace

int main(int argc, char** argv) {
  // glibc's per-thread cache keeps up to 7 freed chunks per small size class, and mallinfo2 counts them as
  // in use: problems of varying sizes would fill it and look like a slow leak of up to a few hundred kB.
  // The soak measures with the cache off (a start-up tunable, hence the re-exec).
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (kBoundsApply && (!tunables || std::string(tunables).find("glibc.malloc.tcache_count=0") == std::string::npos)) {
    ::setenv("GLIBC_TUNABLES", "glibc.malloc.tcache_count=0", 1);
    ::execv("/proc/self/exe", argv);
    std::perror("re-exec with GLIBC_TUNABLES");  // only if exec failed: measure anyway
  }
  const int refinements = argc > 1 ? std::atoi(argv[1]) : 10000;
  const int adjustments = argc > 2 ? std::atoi(argv[2]) : 100;

  // Match sets of several sizes, a few with outliers, and two degenerate ones (the error path is soaked too).
  std::vector<std::vector<lmhls::Match>> sets;
  for (int k = 0; k < 12; ++k) {
    lmhls::TwoViewSpec spec;
    spec.matches = 8 + 61 * k;
    spec.seed = 100 + k;
    spec.outlier_fraction = k % 4 == 3 ? 0.1 : 0.0;
    sets.push_back(lmhls::make_two_view(spec).noisy);
  }
  std::vector<lmhls::Match> collinear;
  for (int i = 0; i < 30; ++i) collinear.push_back({double(i), 2.0 * i + 1, double(i * 7 % 11), double(i * i % 13)});
  sets.push_back(collinear);

  Phase refine{"refinements", refinements};
  for (int it = 0; it < refinements; ++it) {
    const auto& m = sets[std::size_t(it) % sets.size()];
    lmhls::RefineOptions o;
    o.arch = (it / 13) % 2 ? lmhls::RfmArch::kSeed : lmhls::RfmArch::kStream;
    o.precision = (it / 26) % 2 ? lmhls::Precision::kFloat : lmhls::Precision::kDouble;
    o.loss = static_cast<lmhls::RobustLoss>((it / 52) % 3);
    o.residual = (it / 156) % 2 ? lmhls::RfmResidual::kSampson : lmhls::RfmResidual::kSymmetric;
    const bool degenerate = &m == &sets.back();
    try {
      const lmhls::RefineResult r = lmhls::refine_fundamental(m, lmhls::eight_point_fundamental(m), o);
      if (degenerate || !(r.status == "converged" || r.status == "max_iterations")) ++refine.failures;
    } catch (const lmhls::UserError& e) {
      if (!degenerate || e.code() != lmhls::ExitCode::kDegenerate) {
        std::fprintf(stderr, "refinement %d: %s\n", it, e.what());
        ++refine.failures;
      }
    }
    refine.sample(it + 1);
  }
  const bool refine_ok = refine.report();

  Phase adjust{"bundle adjust.", adjustments};
  for (int it = 0; it < adjustments; ++it) {
    lmhls::ba::SyntheticOptions so;
    so.cameras = 4 + it % 5;
    so.points = 60 + 20 * (it % 4);
    so.seed = 1000 + it;
    lmhls::ba::BaOptions o;
    o.max_iterations = 10;
    // All five solvers (dense, sparse, auto, kernel, pcg), both precisions, and every third run of each
    // solver with a robust loss (Huber or Cauchy), so PCG's and the loss's buffers are soaked too.
    o.solver = static_cast<lmhls::ba::SolverKind>(it % 5);
    o.use_float = it % 3 == 2;
    if (it % 7 < 2) o.loss = it % 7 == 0 ? lmhls::RobustLoss::kHuber : lmhls::RobustLoss::kCauchy;
    {
      const lmhls::ba::BaResult r = lmhls::ba::bundle_adjust(lmhls::ba::make_synthetic(so).initial, o);
      if (r.status == lmhls::ba::BaStatus::kNonFinite || r.status == lmhls::ba::BaStatus::kFailed ||
          !(r.final_cost <= r.initial_cost)) {
        std::fprintf(stderr, "adjustment %d: %s, cost %g -> %g\n", it, lmhls::ba::status_name(r.status), r.initial_cost,
                     r.final_cost);
        ++adjust.failures;
      }
    }  // the result is freed before the sample: what remains is what the adjuster kept
    adjust.sample(it + 1);
  }
  const bool adjust_ok = adjust.report();
  if (!kBoundsApply) std::printf("memory bounds not applied under AddressSanitizer (LeakSanitizer checks at exit)\n");
  return refine_ok && adjust_ok ? 0 : 1;
}
