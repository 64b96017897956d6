// The translation unit that builds lmhls_testbench_pch, the precompiled header every testbench reuses.
