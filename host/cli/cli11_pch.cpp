// The translation unit that builds lmhls_cli11, the precompiled CLI11 header of the CLI and the tools.
