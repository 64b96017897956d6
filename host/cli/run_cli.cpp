// The CLI as a function: main() calls it, and so does the tests' fault-injecting binary.
#include <iostream>
#include <utility>
#include <vector>

#include "host/cli/commands.hpp"
#include "host/common/errors.hpp"
#include "host/common/terminal_text.hpp"
#include "lmhls/version.hpp"

namespace lmhls::cli {

int run_cli(int argc, char** argv, const TestSeams& seams) {
  CLI::App app{"lmhls: Levenberg-Marquardt HLS kernels for 3D reconstruction, run in C-simulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "lmhls " LMHLS_VERSION);

  std::vector<std::pair<CLI::App*, CommandRunner>> commands;
  CommandRunner run;
  CLI::App* sub = add_refine_command(app, run);
  commands.emplace_back(sub, run);
  sub = add_ba_command(app, run);
  commands.emplace_back(sub, run);
  sub = add_colmap_command(app, run, seams);
  commands.emplace_back(sub, run);
  sub = add_device_command(app, run);
  commands.emplace_back(sub, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print as CLI11 does; a parse error is one line and exit 2 (usage), as documented.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "lmhls: " << printable(e.what(), 400) << " (see --help)\n";
    return static_cast<int>(ExitCode::kUsage);
  }
  try {
    for (auto& [command, runner] : commands)
      if (command->parsed()) return runner();
  } catch (const UserError& e) {
    std::cerr << "lmhls: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "lmhls: internal error: " << printable(e.what(), 400) << "\n";
    return static_cast<int>(ExitCode::kKernelFailure);
  }
  return static_cast<int>(ExitCode::kUsage);
}

}  // namespace lmhls::cli
