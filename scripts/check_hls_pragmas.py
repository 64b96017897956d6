#!/usr/bin/python3
"""Checks that every '#pragma HLS' in the given files is a pragma Vitis HLS documents, with documented
options spelled correctly and values of the right kind.

Source of the table: AMD UG1399 "Vitis High-Level Synthesis User Guide", chapter "HLS Pragmas"
(releases 2022.2 to 2025.1, each pragma's "Syntax" section). Both the current 'key=value' forms and the
older positional forms the guide still documents (e.g. 'array_partition variable=a complete dim=1',
'interface m_axi port=p', 'dependence variable=x inter RAW true') are accepted. Pragmas the guide lists as
removed or deprecated (resource, data_pack, clock, array_map, inline region, ...) are rejected with the
replacement named. Pragma and option names are case-insensitive, as in the tool.

Integer-valued options accept a literal or a constant name (template parameter, constexpr, A::kB);
Vitis HLS evaluates those in pragmas. An expression with spaces splits into unknown words and is
reported, because the tool's pragma parser splits options at white space too.

Usage: check_hls_pragmas.py PATH...      (exit 0: clean, 1: findings, 2: usage error)
"""

import re
import sys

sys.dont_write_bytecode = True  # keep scripts/ free of __pycache__
from hls_source_lib import blank_comments_and_strings, hls_files, line_of, logical_pragma_lines, matching_close, report

INT = "int"
NAME = "name"
ANY = "any"
BOOL = ("true", "false")


def enum(*values):
    return tuple(v.lower() for v in values)


INTERFACE_MODES = enum("ap_none", "ap_vld", "ap_ack", "ap_hs", "ap_ovld", "ap_memory", "bram", "ap_fifo",
                       "ap_stable", "m_axi", "s_axilite", "axis", "ap_ctrl_none", "ap_ctrl_hs", "ap_ctrl_chain")
BIND_OPS = enum("mul", "add", "sub", "fadd", "fsub", "fdiv", "fexp", "flog", "fmul", "frsqrt", "frecip", "fsqrt",
                "dadd", "dsub", "ddiv", "dexp", "dlog", "dmul", "drsqrt", "drecip", "dsqrt", "hadd", "hsub",
                "hdiv", "hmul", "hsqrt")
BIND_OP_IMPLS = enum("dsp", "fabric", "meddsp", "fulldsp", "maxdsp", "primitivedsp", "nodsp", "auto", "all")
STORAGE_TYPES = enum("fifo", "ram_1p", "ram_1wnr", "ram_2p", "ram_s2p", "ram_t2p", "rom_1p", "rom_2p", "rom_np")
STORAGE_IMPLS = enum("auto", "bram", "bram_ecc", "lutram", "uram", "uram_ecc", "srl", "memory", "block",
                     "distribute")

# pragma -> (options {name: kind}, bare words allowed, required options)
PRAGMAS = {
    "aggregate": ({"variable": NAME, "compact": enum("bit", "byte", "none", "auto")}, (), ("variable",)),
    "alias": ({"ports": ANY, "distance": INT, "offset": ANY}, (), ("ports",)),
    "allocation": ({"instances": ANY, "limit": INT, "type": enum("function", "operation")},
                   enum("function", "operation"), ("instances",)),
    "array_partition": ({"variable": NAME, "type": enum("cyclic", "block", "complete"), "factor": INT,
                         "dim": INT, "off": BOOL}, enum("cyclic", "block", "complete", "off"), ("variable",)),
    "array_reshape": ({"variable": NAME, "type": enum("cyclic", "block", "complete"), "factor": INT,
                       "dim": INT, "off": BOOL}, enum("cyclic", "block", "complete", "off"), ("variable",)),
    "array_stencil": ({"variable": NAME, "off": BOOL}, enum("off"), ("variable",)),
    "bind_op": ({"variable": NAME, "op": BIND_OPS, "impl": BIND_OP_IMPLS, "latency": INT}, (),
                ("variable", "op")),
    "bind_storage": ({"variable": NAME, "type": STORAGE_TYPES, "impl": STORAGE_IMPLS, "latency": INT}, (),
                     ("variable", "type")),
    "cache": ({"port": NAME, "lines": INT, "depth": INT, "ways": INT, "users": INT, "burst": ANY,
               "write_mode": ANY}, (), ("port",)),
    "dataflow": ({}, enum("disable_start_propagation"), ()),
    "dependence": ({"variable": NAME, "class": enum("array", "pointer"), "type": enum("intra", "inter"),
                    "direction": enum("raw", "war", "waw"), "distance": INT, "dependent": BOOL},
                   enum("array", "pointer", "intra", "inter", "raw", "war", "waw", "true", "false"), ()),
    "disaggregate": ({"variable": NAME}, (), ("variable",)),
    "expression_balance": ({"off": BOOL}, enum("off"), ()),
    "function_instantiate": ({"variable": NAME}, (), ("variable",)),
    "inline": ({"off": BOOL}, enum("off", "recursive"), ()),
    "interface": ({"mode": INTERFACE_MODES, "port": NAME, "bundle": NAME, "depth": INT,
                   "offset": enum("slave", "direct", "off"), "latency": INT, "max_read_burst_length": INT,
                   "max_write_burst_length": INT, "num_read_outstanding": INT, "num_write_outstanding": INT,
                   "max_widen_bitwidth": INT, "channel": INT, "register_mode": enum("both", "forward", "reverse",
                                                                                   "off"),
                   "name": NAME, "storage_type": STORAGE_TYPES, "storage_impl": enum("auto", "bram", "uram"),
                   "clock": NAME, "interrupt": INT, "direct_io": BOOL},
                  INTERFACE_MODES + enum("register"), ("port",)),
    "latency": ({"min": INT, "max": INT}, (), ()),
    "loop_flatten": ({"off": BOOL}, enum("off"), ()),
    "loop_merge": ({"force": BOOL}, enum("force"), ()),
    "loop_tripcount": ({"min": INT, "max": INT, "avg": INT}, (), ("max",)),
    "occurrence": ({"cycle": INT, "off": BOOL}, enum("off"), ("cycle",)),
    "performance": ({"target_ti": ANY, "target_tl": ANY, "unit": enum("sec", "cycle")}, (), ()),
    "pipeline": ({"ii": INT, "off": BOOL, "rewind": BOOL, "style": enum("stp", "frp", "flp")},
                 enum("off", "rewind"), ()),
    "protocol": ({"mode": enum("floating", "fixed")}, enum("floating", "fixed"), ()),
    "reset": ({"variable": NAME, "off": BOOL}, enum("off"), ("variable",)),
    "shared": ({"variable": NAME}, (), ("variable",)),
    "stable": ({"variable": NAME}, (), ("variable",)),
    "stream": ({"variable": NAME, "depth": INT, "type": enum("fifo", "pipo", "shared", "unsync"), "off": BOOL},
               enum("off"), ("variable",)),
    "top": ({"name": NAME}, (), ("name",)),
    "unroll": ({"factor": INT, "skip_exit_check": BOOL, "off": BOOL}, enum("skip_exit_check", "off"), ()),
}

REMOVED = {
    "resource": "removed from Vitis HLS: use BIND_OP (operators) or BIND_STORAGE (memories)",
    "data_pack": "removed from Vitis HLS: use AGGREGATE",
    "clock": "removed from Vitis HLS: set the clock in the Tcl script or hls_config.cfg",
    "array_map": "removed from Vitis HLS: partition or reshape the arrays instead",
    "function": "not a Vitis HLS pragma (SmartHLS syntax?)",
    "loop": "not a Vitis HLS pragma (SmartHLS syntax?)",
    "memory": "not a Vitis HLS pragma (SmartHLS syntax?)",
}

# Pragma namespaces other than HLS that may appear in hls/ sources (GCC/clang diagnostics, include guards).
OTHER_NAMESPACES = {"once", "GCC", "clang", "STDC", "message", "pack", "push_macro", "pop_macro", "region",
                    "endregion"}

INT_VALUE = re.compile(r"^(?:-?\d+|[A-Za-z_]\w*(?:::[A-Za-z_]\w*)*|\(?[A-Za-z_0-9:+\-*/()]+\)?)$")
NAME_VALUE = re.compile(r"^[A-Za-z_][\w.\->\[\]:]*$")


def near(word, candidates):
    """A close spelling among candidates, for the message (edit distance <= 2)."""
    def dist(a, b):
        prev = list(range(len(b) + 1))
        for i, ca in enumerate(a, 1):
            cur = [i]
            for j, cb in enumerate(b, 1):
                cur.append(min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb)))
            prev = cur
        return prev[-1]
    best = sorted(candidates, key=lambda c: dist(word, c))
    return best[0] if best and dist(word, best[0]) <= 2 else None


def check_pragma(body):
    """Problems of one pragma (the text after '#pragma HLS'), as a list of strings."""
    tokens = re.findall(r"[^\s=]+\s*=\s*[^\s]+|[^\s]+", body.strip())
    if not tokens:
        return ["empty '#pragma HLS'"]
    name = tokens[0].lower()
    if name in REMOVED:
        return ["'#pragma HLS %s': %s" % (tokens[0], REMOVED[name])]
    if name not in PRAGMAS:
        hint = near(name, PRAGMAS.keys())
        return ["unknown pragma '#pragma HLS %s'%s" % (tokens[0], " (did you mean '%s'?)" % hint if hint else "")]
    options, bare, required = PRAGMAS[name]
    problems, seen = [], set()
    for tok in tokens[1:]:
        if "=" in tok:
            key, value = [s.strip() for s in tok.split("=", 1)]
            k = key.lower()
            if k not in options:
                hint = near(k, options.keys())
                problems.append("'#pragma HLS %s': unknown option '%s'%s" %
                                (name, key, " (did you mean '%s'?)" % hint if hint else ""))
                continue
            if k in seen:
                problems.append("'#pragma HLS %s': option '%s' given twice" % (name, key))
            seen.add(k)
            kind = options[k]
            if kind == INT and not INT_VALUE.match(value):
                problems.append("'#pragma HLS %s': %s=%s is not an integer or constant name" % (name, key, value))
            elif kind == NAME and not NAME_VALUE.match(value):
                problems.append("'#pragma HLS %s': %s=%s is not a name" % (name, key, value))
            elif isinstance(kind, tuple) and value.lower() not in kind:
                problems.append("'#pragma HLS %s': %s=%s is not one of %s" % (name, key, value, "|".join(kind)))
        else:
            w = tok.lower()
            if w not in bare:
                cands = list(bare) + list(options.keys())
                hint = near(w, cands)
                problems.append("'#pragma HLS %s': unknown word '%s'%s" %
                                (name, tok, " (did you mean '%s'?)" % hint if hint else ""))
            else:
                seen.add(w)
    for r in required:
        if r not in seen:
            if name == "interface" and any(m in seen for m in ("ap_ctrl_none", "ap_ctrl_hs", "ap_ctrl_chain")):
                continue
            problems.append("'#pragma HLS %s': required option '%s=' missing" % (name, r))
    if name == "loop_tripcount" and "min" in seen and "max" in seen:
        mn = re.search(r"\bmin\s*=\s*(-?\d+)\b", body, re.I)
        mx = re.search(r"\bmax\s*=\s*(-?\d+)\b", body, re.I)
        if mn and mx and int(mn.group(1)) > int(mx.group(1)):
            problems.append("'#pragma HLS loop_tripcount': min > max")
    return problems


# Rotating lanes (hls/common/accumulator.hpp) move every partial one place a trip: dependences of distance 1,
# which a DEPENDENCE pragma on the lanes ('inter distance=Lanes', 'inter false') would tell the tool to
# ignore. A lane variable is the first argument of add_to_rotating_lanes / rotate_point_lanes, or a
# LaneAccumulator (its .lane).
ROTATING_CALL = re.compile(r"\b(?:add_to_rotating_lanes|rotate_point_lanes)\s*<[^;()]*>\s*\(\s*(\w+)")
LANE_ACCUMULATOR = re.compile(r"\bLaneAccumulator\s*<[^;()]*>\s+(\w+)\s*;")
DEPENDENCE_ON = re.compile(r"#\s*pragma\s+HLS\s+dependence\b[^\n]*\bvariable\s*=\s*(\w+)", re.I)


def enclosing_blocks(text, pos):
    """(open, close) of every brace block around pos, innermost first."""
    blocks, stack = [], []
    for i, ch in enumerate(text[:pos]):
        if ch == "{":
            stack.append(i)
        elif ch == "}" and stack:
            stack.pop()
    for start in reversed(stack):
        blocks.append((start, matching_close(text, start)))
    return blocks


def rotating_lane_dependences(path, text):
    """A DEPENDENCE pragma on a rotating-lane variable inside a loop body that rotates it."""
    findings = []
    uses = [(m.start(), m.group(1)) for m in ROTATING_CALL.finditer(text)]
    for m in LANE_ACCUMULATOR.finditer(text):
        uses += [(a.start(), m.group(1)) for a in re.finditer(r"\b%s\s*\.\s*add\s*\(" % m.group(1), text)]
    for pos, var in uses:
        for start, close in enclosing_blocks(text, pos):
            head = text[max(0, start - 300):start]
            if not re.search(r"\bfor\s*\([^{};]*;[^{};]*;[^{}]*\)\s*$", head):
                continue  # only loop bodies carry the pipeline's pragmas
            for d in DEPENDENCE_ON.finditer(text, start, close if close > 0 else len(text)):
                if d.group(1) == var:
                    findings.append("%s:%d: '#pragma HLS dependence variable=%s' on rotating lanes: their moves are "
                                    "dependences of distance 1, which the pragma would let the tool ignore"
                                    % (path, line_of(text, d.start()), var))
    return sorted(set(findings))


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    files = hls_files(sys.argv[1:])
    findings = []
    for path in files:
        text = blank_comments_and_strings(open(path, encoding="utf-8", errors="replace").read())
        for line, rest in logical_pragma_lines(text):
            m = re.match(r"\s*(\w+)(.*)$", rest)
            if not m:
                continue
            if m.group(1).lower() != "hls":
                # '#pragma once' and other compilers' pragmas are not ours to judge, but a misspelled
                # 'HLS' (HSL, HLs is fine) would make the tool drop the pragma without a word.
                if m.group(1) not in OTHER_NAMESPACES:
                    hint = " (did you mean 'HLS'?)" if near(m.group(1).lower(), ["hls"]) else ""
                    findings.append("%s:%d: unknown '#pragma %s'%s" % (path, line, m.group(1), hint))
                continue
            for p in check_pragma(m.group(2)):
                findings.append("%s:%d: %s" % (path, line, p))
        findings += rotating_lane_dependences(path, text)
        raw = open(path, encoding="utf-8", errors="replace").read()
        for m in re.finditer(r"_Pragma\s*\(\s*\"\s*HLS\s+([^\"]*)\"", raw, re.I):
            line = raw.count("\n", 0, m.start()) + 1
            for p in check_pragma(m.group(1)):
                findings.append("%s:%d: %s" % (path, line, p))
    return report(findings, "check_hls_pragmas", len(files))


if __name__ == "__main__":
    sys.exit(main())
