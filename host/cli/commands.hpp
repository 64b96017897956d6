// Subcommands of the lmhls CLI. Each add_*_command registers its options on `app` and returns the function
// that runs it once the command line has been parsed; that function returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace lmhls::cli {

using CommandRunner = std::function<int()>;

CLI::App* add_refine_command(CLI::App& app, CommandRunner& run);
CLI::App* add_ba_command(CLI::App& app, CommandRunner& run);
CLI::App* add_colmap_command(CLI::App& app, CommandRunner& run);

}  // namespace lmhls::cli
