// Subcommands of the lmhls CLI. Each add_*_command registers its options on `app` and returns the function
// that runs it once the command line has been parsed; that function returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>

namespace lmhls::cli {

using CommandRunner = std::function<int()>;

// Where tests may step into a run. Only code sets them (the test-only binary of
// testbench/colmap/lmhls_with_faults.cpp); no flag or environment variable of the lmhls binary reaches them.
struct TestSeams {
  // `colmap verify`: called before its k-th two_view_geometries row is written, inside the transaction.
  std::function<void(std::size_t rows_written)> before_colmap_row;
};

// The whole CLI: parses argv, runs the subcommand, prints a UserError as one line; returns the exit code.
int run_cli(int argc, char** argv, const TestSeams& seams = {});

CLI::App* add_refine_command(CLI::App& app, CommandRunner& run);
CLI::App* add_ba_command(CLI::App& app, CommandRunner& run);
CLI::App* add_colmap_command(CLI::App& app, CommandRunner& run, const TestSeams& seams);
CLI::App* add_device_command(CLI::App& app, CommandRunner& run);

}  // namespace lmhls::cli
