// The lmhls CLI with a fault injected into `colmap verify`'s write transaction, for the rollback tests of
// test_colmap_pipeline. The fault enters through cli::TestSeams, which only code can set: the released
// lmhls binary has no flag or environment variable that reaches it. Built with the tests, never installed.
//   lmhls_with_faults fail-after K colmap verify ...   a UserError (exit 7) before row K is written
//   lmhls_with_faults kill-after K colmap verify ...   SIGKILL before row K (no clean-up runs)
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>

#include "host/cli/commands.hpp"
#include "host/common/errors.hpp"

int main(int argc, char** argv) {
  const std::string mode = argc > 2 ? argv[1] : "";
  if (mode != "fail-after" && mode != "kill-after") {
    std::cerr << "usage: lmhls_with_faults fail-after|kill-after ROWS LMHLS-ARGUMENTS...\n";
    return 2;
  }
  const std::size_t rows = std::strtoul(argv[2], nullptr, 10);
  lmhls::cli::TestSeams seams;
  seams.before_colmap_row = [mode, rows](std::size_t written) {
    if (written != rows) return;
    if (mode == "kill-after") std::raise(SIGKILL);
    lmhls::fail(lmhls::ExitCode::kOutputUnwritable, "injected failure after " + std::to_string(rows) + " rows");
  };
  argv[2] = argv[0];  // the CLI sees its own name, then the arguments after ROWS
  return lmhls::cli::run_cli(argc - 2, argv + 2, seams);
}
