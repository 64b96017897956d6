#!/usr/bin/python3
"""Checks the generated vendor scripts of every top in a shipped-top list against the files on disk.

For each top <name> of LIST it reads SCRIPTS_DIR/<name>/run_hls.tcl, hls_config.cfg and hls_config_u55c.cfg
and checks:
  * all three exist, and each names the top (set_top / syn.top) and the same clock; the Tcl script and
    hls_config.cfg the same part in the Vivado IP flow (ip_catalog), hls_config_u55c.cfg a U55C platform
    in the Vitis kernel flow (flow_target=vitis, xo);
  * every source, testbench, include directory (-I) and the golden-data directory they name exists, and
    the golden directory holds input.txt and expected.txt;
  * the top is DEFINED (not just declared) as an extern "C" function in a synthesis source they add;
  * the top's header (<source>.hpp next to the defining source, hls/tops/<name>.hpp for shipped tops)
    defines 'constexpr int k<Key> = <value>;' for every size of the list (so the list, the C++ and the
    m_axi depths cannot drift apart);
  * the top is thin: only INTERFACE pragmas, one for every argument and for the return value, every
    m_axi port with a bundle and a depth, one depth per bundle;
  * the Tcl script has the csim/csynth/cosim/export switches, resets the project/solution only under a
    switch (so steps can run in separate invocations), compiles kernel and testbench as C++14 and sets
    the clock uncertainty explicitly (the cfg too);
  * no path in either script is absolute (the tree can move): the Tcl script finds the source root from
    its own location ([info script]), the cfg names files relative to its own directory.

Usage: check_hls_vendor_scripts.py --list LIST --scripts-dir DIR --repo ROOT
Exit 0: all consistent; 1: problems (each printed); 2: usage error.
"""

import argparse
import os
import re
import shlex
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hls_source_lib as lib  # noqa: E402


def tcl_values(text, script_dir):
    """Values of 'set var "value"' / 'set var [lmhls_setting ENV "default"]' lines (defaults taken), with
    the relocatable forms resolved: root = [file normalize [file join $script_dir "REL"]], and
    [file join $root "PATH"]."""
    vals = {"script_dir": script_dir}
    for m in re.finditer(r'^\s*set\s+(\w+)\s+(.+?)\s*$', text, re.M):
        v = m.group(2)
        d = re.match(r'^\[lmhls_setting\s+\w+\s+"?([^"\]]*)"?\]$', v)
        r = re.match(r'^\[file normalize \[file join \$script_dir "([^"]*)"\]\]$', v)
        j = re.match(r'^\[file join \$(\w+) "([^"]*)"\]$', v)
        if d:
            v = d.group(1)
        elif r:
            v = os.path.normpath(os.path.join(script_dir, r.group(1)))
        elif j:
            v = os.path.normpath(os.path.join(vals.get(j.group(1), "?"), j.group(2)))
        vals[m.group(1)] = subst(v.strip('"'), vals)
    return vals


def subst(s, vals):
    return re.sub(r"\$\{?(\w+)\}?", lambda m: vals.get(m.group(1), m.group(0)), s)


def defines_extern_c(path, top):
    try:
        text = open(path, encoding="utf-8", errors="replace").read()
    except OSError:
        return False
    return lib.top_parameter_declarations(text, top) is not None


def top_parameters(text, top):
    names = []
    for prm in lib.top_parameter_declarations(text, top) or []:
        ids = re.findall(r"[A-Za-z_]\w*", prm)
        if ids:
            names.append(ids[-1])
    return names


def check_interface(name, path, problems):
    """The top is a thin wrapper: only INTERFACE pragmas; every argument and the return value get one;
    every m_axi port names a bundle and a depth, and all ports of one bundle share their depth (Vitis HLS
    falls back to default options when ports of a bundle disagree: UG1448, HLS 200-466)."""
    text = open(path, encoding="utf-8", errors="replace").read()
    ports, bundles = set(), {}
    for m in re.finditer(r"^[ \t]*#[ \t]*pragma[ \t]+HLS[ \t]+(\w+)(.*)$", text, re.M | re.I):
        kind, rest = m.group(1).lower(), m.group(2)
        if kind != "interface":
            problems.append("%s: %s: '#pragma HLS %s' in the top: a top carries interface pragmas only "
                            "(put the rest in the kernel template)" % (name, path, m.group(1)))
            continue
        opts = dict(re.findall(r"(\w+)\s*=\s*(\S+)", rest))
        port = opts.get("port")
        if port:
            ports.add(port)
        mode = opts.get("mode", rest.split()[0] if rest.split() else "").lower()
        if mode == "m_axi":
            if "bundle" not in opts or "depth" not in opts:
                problems.append("%s: m_axi port %s needs bundle= and depth=" % (name, port))
                continue
            bundles.setdefault(opts["bundle"], set()).add(opts["depth"])
    for b, depths in sorted(bundles.items()):
        if len(depths) > 1:
            problems.append("%s: m_axi bundle %s mixes depths %s: give its ports one depth (the largest)" %
                            (name, b, ", ".join(sorted(depths))))
    for prm in top_parameters(text, name) + ["return"]:
        if prm not in ports:
            problems.append("%s: argument '%s' of the top has no INTERFACE pragma" % (name, prm))


def check_flags(flags, where, problems):
    for tok in shlex.split(flags):
        if tok.startswith("-I") and not os.path.isdir(tok[2:]):
            problems.append("%s: include directory %s does not exist" % (where, tok[2:]))


def check_top(top, scripts_dir, repo, problems):
    name = top["name"]
    parts = top.get("parts", ["kc705", "u55c"])
    syn_files, settings = {}, {"clock": set(), "part": set()}
    tcl_path = os.path.join(scripts_dir, name, "run_hls.tcl")
    cfg_path = os.path.join(scripts_dir, name, "hls_config.cfg")
    vitis_path = os.path.join(scripts_dir, name, "hls_config_u55c.cfg")
    # The flow follows the part: the KC705's scripts only for a top of its design, the U55C's likewise.
    for part, paths in (("kc705", (tcl_path, cfg_path)), ("u55c", (vitis_path,))):
        for path in paths:
            if part in parts and not os.path.isfile(path):
                problems.append("%s: generated script %s is missing" % (name, path))
            if part not in parts and os.path.isfile(path):
                problems.append("%s: %s is a script for the %s, whose design the top is not of" % (name, path, part))
    if "kc705" in parts:
        if not os.path.isfile(tcl_path) or not os.path.isfile(cfg_path):
            return
        check_kc705_scripts(name, tcl_path, cfg_path, syn_files, settings, problems)
    if "u55c" in parts and os.path.isfile(vitis_path):
        vitis = check_cfg(name, vitis_path, syn_files, settings, problems)
        if vitis.get("flow_target") != ["vitis"] or vitis.get("package.output.format") != ["xo"]:
            problems.append("%s: hls_config_u55c.cfg is not the Vitis kernel flow (flow_target=vitis, xo)" % name)
        if not re.match(r"^xilinx_u55c_", vitis.get("platform", [""])[0]) or "part" in vitis:
            problems.append("%s: hls_config_u55c.cfg names no U55C platform (or a part beside it): %s" %
                            (name, vitis.get("platform")))
    for what in ("part", "clock") if "kc705" in parts else ("clock",):
        if len(settings[what]) != 1 or "?" in settings[what]:
            problems.append("%s: %s differs between or is missing from the scripts: %s" %
                            (name, what, sorted(settings[what])))
    for g in settings.get("golden", set()):
        for f in ("input.txt", "expected.txt"):
            if not os.path.isfile(os.path.join(g, f)):
                problems.append("%s: golden data %s/%s does not exist" % (name, g, f))
    if not settings.get("golden"):
        problems.append("%s: the scripts pass no golden-data directory to the testbench" % name)
    check_top_sources(top, name, syn_files, repo, problems)


def check_kc705_scripts(name, tcl_path, cfg_path, syn_files, settings, problems):
    """The KC705's Tcl script and Vivado IP-flow cfg of one top."""
    # --- Tcl
    text = open(tcl_path, encoding="utf-8").read()
    vals = tcl_values(text, os.path.dirname(os.path.abspath(tcl_path)))
    code = "\n".join(l for l in text.split("\n") if not l.lstrip().startswith("#"))
    for m in re.finditer(r'"(/[^"]*)"', code):
        problems.append("%s: run_hls.tcl holds the absolute path %s: the hand-off cannot move" % (name, m.group(1)))
    code_lines = [l for l in code.split("\n") if l.strip()]
    for k, line in enumerate(code_lines):
        m = re.match(r"\s*(open_project|open_solution)\b(.*)$", line)
        if m and "-reset" in m.group(2):
            if k == 0 or not re.match(r"\s*if\s*\{\$do_reset\}\s*\{\s*$", code_lines[k - 1]):
                problems.append("%s: run_hls.tcl: '%s -reset' outside the reset switch: a cosim or export "
                                "run would delete the synthesized solution" % (name, m.group(1)))
    for var in ("kernel_flags", "tb_flags"):
        if "-std=c++14" not in vals.get(var, ""):
            problems.append("%s: run_hls.tcl: %s does not compile as C++14 (-std=c++14)" % (name, var))
    if not re.search(r"^\s*set_clock_uncertainty\s+\S+", code, re.M):
        problems.append("%s: run_hls.tcl does not set the clock uncertainty (the tool default is 27%%)" % name)
    m = re.search(r"^\s*set_top\s+(\S+)", text, re.M)
    tcl_top = subst(m.group(1), vals) if m else None
    if tcl_top != name:
        problems.append("%s: run_hls.tcl sets top '%s'" % (name, tcl_top))
    for m in re.finditer(r"^\s*add_files\s+(.*)$", text, re.M):
        args = shlex.split(subst(m.group(1), vals))
        is_tb = "-tb" in args
        files = [a for i, a in enumerate(args) if not a.startswith("-") and (i == 0 or args[i - 1] != "-cflags")]
        flags = [args[i + 1] for i, a in enumerate(args) if a == "-cflags" and i + 1 < len(args)]
        for f in files:
            if not os.path.isfile(f):
                problems.append("%s: run_hls.tcl adds %s, which does not exist" % (name, f))
            elif not is_tb:
                syn_files[f] = True
        for fl in flags:
            check_flags(fl, "%s: run_hls.tcl" % name, problems)
    for step in ("csim_design", "csynth_design", "cosim_design", "export_design"):
        if not re.search(r"if\s*\{\$\w+\}\s*\{\s*" + step, text):
            problems.append("%s: run_hls.tcl has no switch around %s" % (name, step))
    for m in re.finditer(r"(?:csim_design|cosim_design)\s+-argv\s+(\S+)", text):
        settings.setdefault("golden", set()).add(subst(m.group(1), vals))
    settings.setdefault("part", set()).add(vals.get("part", "?"))
    settings.setdefault("clock", set()).add(vals.get("clock_ns", "?"))

    cfg = check_cfg(name, cfg_path, syn_files, settings, problems)
    if cfg.get("flow_target") != ["vivado"] or cfg.get("package.output.format") != ["ip_catalog"]:
        problems.append("%s: hls_config.cfg is not the Vivado IP flow (flow_target=vivado, ip_catalog)" % name)
    settings["part"].add(cfg.get("part", ["?"])[0])


def check_cfg(name, cfg_path, syn_files, settings, problems):
    """Checks one unified-flow cfg (hls_config.cfg or hls_config_u55c.cfg) and returns its keys' values."""
    base = os.path.basename(cfg_path)
    cfg = {}
    cfg_dir = os.path.dirname(os.path.abspath(cfg_path))
    for line in open(cfg_path, encoding="utf-8"):
        line = line.strip()
        if not line or line.startswith("#") or line.startswith("["):
            continue
        key, _, value = line.partition("=")
        key, value = key.strip(), value.strip()
        if key in ("syn.file", "tb.file", "csim.argv", "cosim.argv", "syn.file_cflags", "tb.file_cflags"):
            if value.startswith("/") or re.search(r"-I/", value):
                problems.append(("%s: " + base + " %s=%s is absolute: the hand-off cannot move") % (name, key, value))
            f, sep, flags = value.partition(",")
            f = os.path.normpath(os.path.join(cfg_dir, f))
            flags = re.sub(r"-I(\S+)", lambda mm: "-I" + os.path.normpath(os.path.join(cfg_dir, mm.group(1))), flags)
            value = f + sep + flags
            if key.endswith("_cflags") and "-std=c++14" not in flags:
                problems.append(("%s: " + base + " %s does not compile as C++14 (-std=c++14)") % (name, key))
        cfg.setdefault(key, []).append(value)
    if cfg.get("syn.top") != [name]:
        problems.append(("%s: " + base + " syn.top is %s") % (name, cfg.get("syn.top")))
    for key in ("syn.file", "tb.file"):
        if not cfg.get(key):
            problems.append(("%s: " + base + " has no %s") % (name, key))
        for f in cfg.get(key, []):
            if not os.path.isfile(f):
                problems.append(("%s: " + base + " %s=%s does not exist") % (name, key, f))
            elif key == "syn.file":
                syn_files[f] = True
    for key in ("syn.file_cflags", "tb.file_cflags"):
        for v in cfg.get(key, []):
            f, _, flags = v.partition(",")
            if not os.path.isfile(f):
                problems.append(("%s: " + base + " %s names %s, which does not exist") % (name, key, f))
            check_flags(flags, "%s: hls_config.cfg" % name, problems)
    for key in ("csim.argv", "cosim.argv"):
        for v in cfg.get(key, []):
            settings.setdefault("golden", set()).add(v)
    if not cfg.get("clock_uncertainty"):
        problems.append(("%s: " + base + " does not set clock_uncertainty (the tool default is 27%%)") % name)
    settings["clock"].add(re.sub(r"ns$", "", cfg.get("clock", ["?"])[0]))
    return cfg


def check_top_sources(top, name, syn_files, repo, problems):
    # --- the top exists, with the listed sizes, and is a thin interface-only wrapper
    defining = [f for f in syn_files if defines_extern_c(f, name)]
    if not defining:
        problems.append("%s: no synthesis source named by the scripts defines extern \"C\" %s(...)" % (name, name))
    for f in defining:
        check_interface(name, f, problems)
    header = os.path.splitext(defining[0])[0] + ".hpp" if defining else os.path.join(repo, "hls", "tops", name + ".hpp")
    htext = open(header, encoding="utf-8").read() if os.path.isfile(header) else None
    if htext is None:
        problems.append("%s: header %s does not exist" % (name, header))
    else:
        for key, value in top["sizes"].items():
            if not re.search(r"\bconstexpr\s+int\s+k%s\s*=\s*%s\s*;" % (re.escape(key), re.escape(value)), htext):
                problems.append("%s: %s does not define 'constexpr int k%s = %s;' (listed size)" %
                                (name, header, key, value))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--list", required=True)
    ap.add_argument("--scripts-dir", required=True)
    ap.add_argument("--repo", required=True)
    args = ap.parse_args()
    try:
        tops = lib.read_shipped_tops(args.list)
    except (OSError, ValueError) as e:
        print("check_hls_vendor_scripts: %s" % e)
        return 2
    problems = []
    if not tops:
        problems.append("%s lists no top" % args.list)
    for top in tops:
        check_top(top, args.scripts_dir, args.repo, problems)
    for p in problems:
        print("check_hls_vendor_scripts: " + p)
    if problems:
        return 1
    print("check_hls_vendor_scripts: %d top(s): scripts name existing files, existing tops and listed sizes: %s" %
          (len(tops), ", ".join(t["name"] for t in tops)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
