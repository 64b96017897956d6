// lmhls: the command-line front end. Subcommands live in host/<area>/*_command.cpp.
#include <iostream>
#include <utility>
#include <vector>

#include "host/cli/commands.hpp"
#include "host/common/errors.hpp"
#include "lmhls/version.hpp"
#include "host/common/input_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lmhls: Levenberg-Marquardt HLS kernels for 3D reconstruction, run in C-simulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "lmhls " LMHLS_VERSION);

  std::vector<std::pair<CLI::App*, lmhls::cli::CommandRunner>> commands;
  lmhls::cli::CommandRunner run;
  CLI::App* sub = lmhls::cli::add_refine_command(app, run);
  commands.emplace_back(sub, run);
  sub = lmhls::cli::add_ba_command(app, run);
  commands.emplace_back(sub, run);
  sub = lmhls::cli::add_colmap_command(app, run);
  commands.emplace_back(sub, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print as CLI11 does; a parse error is one line and exit 2 (usage), as documented.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "lmhls: " << lmhls::printable(e.what(), 400) << " (see --help)\n";
    return static_cast<int>(lmhls::ExitCode::kUsage);
  }
  try {
    for (auto& [command, runner] : commands)
      if (command->parsed()) return runner();
  } catch (const lmhls::UserError& e) {
    std::cerr << "lmhls: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "lmhls: internal error: " << e.what() << "\n";
    return static_cast<int>(lmhls::ExitCode::kKernelFailure);
  }
  return static_cast<int>(lmhls::ExitCode::kUsage);
}
