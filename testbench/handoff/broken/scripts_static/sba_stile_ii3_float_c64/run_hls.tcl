# Fixture: a generated Tcl script with the mistakes the checker rejects (absolute paths, unconditional reset, C++17,
# default clock uncertainty). check_hls_vendor_scripts.py must reject it for each of those.
set top          "sba_stile_ii3_float_c64"
set top_source   "/home/user/lmhls/hls/tops/sba_stile_ii3_float_c64.cpp"
set tb_source    "/home/user/lmhls/testbench/handoff/tb_sba_stile_ii3_float_c64.cpp"
set golden_dir   "/home/user/lmhls/data/golden/sba_stile_ii3_float_c64"
set kernel_flags "-I/home/user/lmhls -std=c++17"
set tb_flags     "-I/home/user/lmhls -std=c++17"
set part         "xc7k325tffg900-2"
set clock_ns     "5"
set do_csim 1
set do_csynth 1
set do_cosim 0
set do_export 0
open_project -reset ${top}_prj
set_top $top
add_files $top_source -cflags $kernel_flags
add_files -tb $tb_source -cflags $tb_flags
open_solution -reset solution1 -flow_target vivado
set_part $part
create_clock -period $clock_ns -name default
if {$do_csim}   { csim_design -argv $golden_dir }
if {$do_csynth} { csynth_design }
if {$do_cosim}  { cosim_design -argv $golden_dir }
if {$do_export} { export_design -format ip_catalog }
exit
