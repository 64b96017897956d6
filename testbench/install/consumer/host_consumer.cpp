// Links the installed RFM component alone (lmhls::rfm; built against lmhls::host too) and runs the
// refinement of `lmhls refine --matches`:
// read the match file, normalised 8-point start, RFM kernel. Exit 0 only if the kernel converges and
// the refined RMS residual is below the 8-point start's (the least-squares refinement cannot end above
// its start; equality would mean nothing ran).
#include <cstdio>
#include <iostream>

#include "host/common/errors.hpp"
#include "host/rfm/refine.hpp"
#include "lmhls/version.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: host_consumer MATCHES.txt\n";
    return 2;
  }
  try {
    const std::vector<lmhls::Match> matches = lmhls::read_matches_file(argv[1]);
    const lmhls::RefineResult r =
        lmhls::refine_fundamental(matches, lmhls::eight_point_fundamental(matches), lmhls::RefineOptions{});
    std::printf("lmhls %s: %d matches, status %s, rms %.6f -> %.6f px\n", LMHLS_VERSION, r.matches,
                r.status.c_str(), r.rms_initial_px, r.rms_final_px);
    return r.status == "converged" && r.rms_final_px < r.rms_initial_px ? 0 : 1;
  } catch (const lmhls::UserError& e) {
    std::cerr << "host_consumer: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
}
