// lmhls: the command-line front end. Subcommands live in host/<area>/*_command.cpp.
#include "host/cli/commands.hpp"

int main(int argc, char** argv) { return lmhls::cli::run_cli(argc, argv); }
