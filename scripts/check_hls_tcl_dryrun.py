#!/usr/bin/python3
"""Runs generated Vitis Tcl scripts (run_hls.tcl) under tclsh with stub Vitis HLS commands.

No vendor tool runs here, but the scripts' own logic can: every Vitis command (open_project, add_files,
csim_design, ...) is replaced by a stub that logs its arguments (add_files also checks that the file and
every -I directory exist). For each script this runs three separate invocations in one fresh project
directory, as a user would on the vendor machine, and checks:
  1. a synthesis run (LMHLS_CSIM=1 LMHLS_CSYNTH=1): -reset on open_project and open_solution, both sources
     added, C++14 flags, part, clock and an explicit clock uncertainty set, csim then csynth;
  2. a cosim-only run (LMHLS_CSIM=0 LMHLS_CSYNTH=0 LMHLS_COSIM=1): NO -reset (the synthesized solution is
     kept), no files added again, cosim_design only, with the golden directory;
  3. an export-only run: no -reset, export_design only.
Usage: check_hls_tcl_dryrun.py --tclsh TCLSH --work DIR SCRIPT [SCRIPT ...]
"""

import argparse
import os
import shutil
import subprocess
import sys

STUBS = r'''
proc lmhls_log {args} { puts "LOG [join $args { }]" }
proc open_project {args} { lmhls_log open_project {*}$args; file mkdir [lindex $args end] }
proc open_solution {args} { lmhls_log open_solution {*}$args }
proc set_top {args} { lmhls_log set_top {*}$args }
proc set_part {args} { lmhls_log set_part {*}$args }
proc create_clock {args} { lmhls_log create_clock {*}$args }
proc set_clock_uncertainty {args} { lmhls_log set_clock_uncertainty {*}$args }
proc add_files {args} {
  set files {}
  set flags ""
  for {set i 0} {$i < [llength $args]} {incr i} {
    set a [lindex $args $i]
    if {$a eq "-cflags"} { incr i; set flags [lindex $args $i]; continue }
    if {$a eq "-tb"} { continue }
    lappend files $a
  }
  foreach f $files { if {![file isfile $f]} { puts "MISSING file $f" } }
  foreach tok $flags {
    if {[string match -I* $tok] && ![file isdirectory [string range $tok 2 end]]} { puts "MISSING include $tok" }
  }
  lmhls_log add_files {*}$args
}
proc csim_design {args} { lmhls_log csim_design {*}$args; lmhls_check_golden $args }
proc cosim_design {args} { lmhls_log cosim_design {*}$args; lmhls_check_golden $args }
proc csynth_design {args} { lmhls_log csynth_design }
proc export_design {args} { lmhls_log export_design {*}$args }
proc lmhls_check_golden {args} {
  set argv [lindex [lindex $args 0] end]
  foreach f {input.txt expected.txt} { if {![file isfile [file join $argv $f]]} { puts "MISSING golden $argv/$f" } }
}
rename exit lmhls_real_exit
proc exit {args} { }
'''


def run(tclsh, script, project_dir, env_extra):
    env = dict(os.environ)
    for k in list(env):
        if k.startswith("LMHLS_"):
            del env[k]
    env.update(env_extra)
    env["LMHLS_PROJECT_DIR"] = project_dir
    code = STUBS + "\nsource {%s}\n" % os.path.abspath(script)
    p = subprocess.run([tclsh], input=code, capture_output=True, text=True, env=env, cwd=project_dir)
    return p.returncode, p.stdout + p.stderr


def check(script, tclsh, work, problems):
    name = os.path.basename(os.path.dirname(os.path.abspath(script)))
    proj = os.path.join(work, name)
    shutil.rmtree(proj, ignore_errors=True)
    os.makedirs(proj)
    runs = [("synthesis run", {"LMHLS_CSIM": "1", "LMHLS_CSYNTH": "1", "LMHLS_COSIM": "0", "LMHLS_EXPORT": "0"}),
            ("cosim-only run", {"LMHLS_CSIM": "0", "LMHLS_CSYNTH": "0", "LMHLS_COSIM": "1", "LMHLS_EXPORT": "0"}),
            ("export-only run", {"LMHLS_CSIM": "0", "LMHLS_CSYNTH": "0", "LMHLS_COSIM": "0", "LMHLS_EXPORT": "1"})]
    for what, env in runs:
        rc, out = run(tclsh, script, proj, env)
        log = [l[4:] for l in out.splitlines() if l.startswith("LOG ")]
        cmds = [l.split()[0] for l in log]
        where = "%s: %s" % (name, what)
        if rc != 0:
            problems.append("%s: tclsh failed (%d): %s" % (where, rc, out.strip().splitlines()[-1:]))
            continue
        for l in out.splitlines():
            if l.startswith("MISSING"):
                problems.append("%s: %s" % (where, l))
        resets = [l for l in log if l.split()[0] in ("open_project", "open_solution") and "-reset" in l.split()]
        steps = [c for c in cmds if c.endswith("_design")]
        if what == "synthesis run":
            if len(resets) != 2:
                problems.append("%s: expected -reset on open_project and open_solution, got %s" % (where, resets))
            adds = [l for l in log if l.startswith("add_files")]
            if len(adds) != 2 or not all("-std=c++14" in l for l in adds):
                problems.append("%s: expected two add_files with -std=c++14, got %s" % (where, adds))
            if steps != ["csim_design", "csynth_design"]:
                problems.append("%s: steps %s, expected csim_design csynth_design" % (where, steps))
            for c in ("set_part", "create_clock", "set_clock_uncertainty"):
                if c not in cmds:
                    problems.append("%s: %s not called" % (where, c))
        else:
            if resets:
                problems.append("%s: %s would delete the synthesized solution" % (where, resets))
            if "add_files" in cmds:
                problems.append("%s: files added again to an existing project" % where)
            want = ["cosim_design"] if what == "cosim-only run" else ["export_design"]
            if steps != want:
                problems.append("%s: steps %s, expected %s" % (where, steps, want))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tclsh", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("scripts", nargs="+")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    problems = []
    for s in args.scripts:
        if not os.path.isfile(s):
            problems.append("%s does not exist" % s)
            continue
        check(s, args.tclsh, args.work, problems)
    for p in problems:
        print("check_hls_tcl_dryrun: " + p)
    if problems:
        return 1
    print("check_hls_tcl_dryrun: %d script(s): synthesis run resets, cosim-only and export-only runs reuse the "
          "solution; every file, include directory and golden directory resolves" % len(args.scripts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
