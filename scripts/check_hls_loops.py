#!/usr/bin/python3
"""Checks the loop rules of hls/ (see docs/vitis_handoff.md, "Synthesizability checks"):

  1. every loop (for, while, do) carries a label ("RoleName:" right before the keyword), because labels
     are how Tcl directives, schedule viewers and synthesis reports refer to loops;
  2. every loop whose trip count is not a compile-time constant has "#pragma HLS LOOP_TRIPCOUNT" in its
     own body (not in a nested loop), or the latency report of the vendor tool shows "?" for it;
  3. loop-only pragmas (LOOP_TRIPCOUNT, UNROLL, LOOP_FLATTEN, LOOP_MERGE) sit inside a loop body: one
     written above its 'for' applies to nothing.

A loop bound is compile-time when every name in the condition (and in the initial value of the loop
variable) is a literal, a template parameter, a constexpr/const name (from any file scanned or given with
--context), a name following the project's kConstant or ALL_CAPS conventions, or a constexpr function
call, or an induction variable of an enclosing loop that is itself compile-time bounded (triangular
loops such as 'for (c = r; c < 9; ++c)': the maximum trip count is still a constant the tool derives).
Anything else (a function parameter, a member read through '.', a runtime call) is runtime.
while and do loops are always treated as runtime-bound.

Exemption: loops inside constexpr functions. C++17 forbids labels there ([dcl.constexpr]/3: no
identifier label), and such functions are evaluated by the front end when their result is a constant,
so there is no hardware loop for a label or tripcount to describe. Calling one at run time would still
synthesize a loop; the kernels only use them in constant expressions.

Usage: check_hls_loops.py [--context DIR]... PATH...    (exit 0: clean, 1: findings, 2: usage error)
"""

import argparse
import re
import sys

sys.dont_write_bytecode = True  # keep scripts/ free of __pycache__
from hls_source_lib import blank_comments_and_strings, hls_files, line_of, matching_close, report, split_top_level

KEYWORDS = {
    "int", "unsigned", "signed", "long", "short", "char", "bool", "auto", "const", "constexpr", "float",
    "double", "void", "std", "size_t", "ptrdiff_t", "int8_t", "int16_t", "int32_t", "int64_t", "uint8_t",
    "uint16_t", "uint32_t", "uint64_t", "sizeof", "true", "false", "static_cast", "decltype", "typename",
    "template", "nullptr",
}
NOT_LOOP_LABELS = {"default", "public", "private", "protected"}
LOOP_ONLY_PRAGMAS = {"loop_tripcount", "unroll", "loop_flatten", "loop_merge"}


def blank_preprocessor(code):
    """Blanks preprocessor lines (keeping newlines) so '#pragma' text never looks like code."""
    out = []
    cont = False
    for line in code.split("\n"):
        if cont or re.match(r"\s*#", line):
            cont = line.rstrip().endswith("\\")
            out.append(" " * len(line))
        else:
            out.append(line)
    return "\n".join(out)


def template_parameters(code):
    names = set()
    for m in re.finditer(r"\btemplate\s*<", code):
        start = m.end() - 1
        depth, k = 0, start
        while k < len(code):
            if code[k] == "<":
                depth += 1
            elif code[k] == ">":
                depth -= 1
                if depth == 0:
                    break
            k += 1
        inner = code[start + 1:k]
        parts = split_top_level(inner, ",", "<(", ">)")
        for p in parts:
            p = p.split("=")[0]
            ids = re.findall(r"[A-Za-z_]\w*", p)
            if ids:
                names.add(ids[-1])
    return names


def constant_names(code):
    names = set()
    for m in re.finditer(r"\bconstexpr\b[^;{=]*?\b([A-Za-z_]\w*)\s*(?:=|\(|\{)", code):
        names.add(m.group(1))
    for m in re.finditer(r"\bconst\s+(?:unsigned\s+|signed\s+)?(?:int|long|short|char|std::size_t|size_t)\s+"
                         r"([A-Za-z_]\w*)\s*=", code):
        names.add(m.group(1))
    for m in re.finditer(r"\benum\b[^{;]*\{([^}]*)\}", code):
        for e in re.findall(r"([A-Za-z_]\w*)\s*(?:=|,|$)", m.group(1)):
            names.add(e)
    return names


def is_constant_name(name, consts):
    return (name in consts or re.match(r"^k[A-Z0-9]", name) is not None or
            re.match(r"^[A-Z][A-Z0-9_]*$", name) is not None)


def runtime_names(expr, loop_vars, consts):
    """Names in expr that make it a runtime value."""
    bad = []
    for m in re.finditer(r"[A-Za-z_]\w*", expr):
        name = m.group(0)
        before = expr[:m.start()].rstrip()
        after = expr[m.end():].lstrip()
        if name in KEYWORDS or name in loop_vars:
            continue
        if re.match(r"^\d", name):
            continue
        if after.startswith("::"):
            continue  # a qualifier (namespace or type); the qualified member decides
        if before.endswith(".") or before.endswith("->"):
            if not is_constant_name(name, consts):
                bad.append(name)
            continue
        if is_constant_name(name, consts):
            continue
        bad.append(name)
    return bad


def blocks(code):
    """List of (open, close, header) for every brace block; header is the text since the previous ; { }."""
    result, stack = [], []
    last_sep = 0
    for k, ch in enumerate(code):
        if ch == "{":
            stack.append((k, code[last_sep:k]))
            last_sep = k + 1
        elif ch == "}":
            if stack:
                o, h = stack.pop()
                result.append((o, k, h))
            last_sep = k + 1
        elif ch == ";":
            last_sep = k + 1
    return result


def in_constexpr_function(pos, blks):
    for o, c, h in blks:
        if o < pos < c and re.search(r"(?<!\bif)\s\bconstexpr\b|^\s*constexpr\b", h) and "(" in h and \
                not re.search(r"\bif\s+constexpr\b", h):
            return True
    return False


def statement_end(code, pos):
    """End offset of the statement starting at pos (a brace block or up to the next ';')."""
    k = pos
    while k < len(code) and code[k].isspace():
        k += 1
    if k < len(code) and code[k] == "{":
        return k, matching_close(code, k)
    m = re.compile(r"[;{]").search(code, k)
    if not m:
        return k, len(code)
    if m.group(0) == "{":
        return k, matching_close(code, m.start())
    return k, m.start()


def find_loops(code):
    loops = []
    do_tails = set()
    for m in re.finditer(r"\b(for|while|do)\b", code):
        kw, pos = m.group(1), m.start()
        if kw == "do":
            body_start, body_end = statement_end(code, m.end())
            t = re.compile(r"\s*while\b").match(code, body_end + 1)
            if t:
                do_tails.add(t.end() - len("while"))
            loops.append({"kw": kw, "pos": pos, "header": None, "body": (body_start, body_end)})
            continue
        k = m.end()
        while k < len(code) and code[k].isspace():
            k += 1
        if k >= len(code) or code[k] != "(":
            continue
        close = matching_close(code, k)
        if close < 0:
            continue
        rest = code[close + 1:].lstrip()
        if kw == "while" and rest.startswith(";"):
            do_tails.add(pos)
        body_start, body_end = statement_end(code, close + 1)
        loops.append({"kw": kw, "pos": pos, "header": code[k + 1:close], "body": (body_start, body_end)})
    return [lp for lp in loops if not (lp["kw"] == "while" and lp["pos"] in do_tails)]


def label_before(code, pos):
    prefix = code[max(0, pos - 300):pos].rstrip()
    m = re.search(r"(?<![:\w])([A-Za-z_]\w*)\s*:$", prefix)
    if not m:
        return None
    name = m.group(1)
    if name in NOT_LOOP_LABELS or re.search(r"\bcase\s+$", prefix[:m.start()]):
        return None
    return name


def check_file(path, consts_global):
    text = open(path, encoding="utf-8", errors="replace").read()
    blanked = blank_comments_and_strings(text)
    code = blank_preprocessor(blanked)
    consts = consts_global | template_parameters(code) | constant_names(code)
    blks = blocks(code)
    loops = find_loops(code)
    pragmas = []
    for lm in re.finditer(r"^[ \t]*#[ \t]*pragma[ \t]+HLS[ \t]+(\w+)", blanked, re.M | re.I):
        pragmas.append((lm.start(), lm.group(1).lower()))
    findings = []
    static_vars = []  # (body span, loop variables) of compile-time-bounded for loops seen so far
    for lp in loops:
        line = line_of(text, lp["pos"])
        where = "%s:%d" % (path, line)
        if in_constexpr_function(lp["pos"], blks):
            continue
        label = label_before(code, lp["pos"])
        if not label:
            findings.append("%s: '%s' loop has no label (write 'RoleName:' right before '%s')" %
                            (where, lp["kw"], lp["kw"]))
        name = label or ("'%s' loop" % lp["kw"])
        if lp["kw"] == "for":
            parts = split_top_level(lp["header"], ";")
            if len(parts) != 3:
                continue  # range-for: bounded by its (fixed-size) array
            init, cond = parts[0], parts[1]
            loop_vars = set(re.findall(r"([A-Za-z_]\w*)\s*(?:=(?!=)|\{)", init))
            init_values = " ".join(p.split("=", 1)[1] for p in split_top_level(init, ",") if "=" in p)
            # Induction variables of enclosing loops that are themselves compile-time bounded keep this
            # loop's maximum trip count a compile-time constant (triangular loops, unrolled tree levels).
            outer = set()
            for (s0, s1), names in static_vars:
                if s0 < lp["pos"] < s1:
                    outer |= names
            why = runtime_names(cond + " " + init_values, loop_vars | outer, consts)
            if not why:
                static_vars.append((lp["body"], loop_vars))
                continue
            reason = "runtime bound (%s)" % ", ".join(sorted(set(why)))
        else:
            reason = "data-dependent trip count ('%s' loop)" % lp["kw"]
        b0, b1 = lp["body"]
        nested = [(o["body"][0], o["body"][1]) for o in loops if o is not lp and b0 < o["pos"] < b1]
        own = [kind for off, kind in pragmas
               if b0 <= off <= b1 and not any(n0 <= off <= n1 for n0, n1 in nested)]
        if "loop_tripcount" not in own:
            findings.append("%s: loop %s has a %s but no '#pragma HLS LOOP_TRIPCOUNT min=.. max=..' in its body"
                            % (where, name, reason))
    # Loop pragmas outside every loop body apply to nothing (the tool warns at best): typically written
    # above the 'for' instead of as the first line of its body.
    for off, kind in pragmas:
        if kind in LOOP_ONLY_PRAGMAS and not any(lp["body"][0] <= off <= lp["body"][1] for lp in loops):
            findings.append("%s:%d: '#pragma HLS %s' is not inside a loop body (put it on the first line "
                            "of the loop's body)" % (path, line_of(text, off), kind.upper()))
    return findings


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--context", action="append", default=[],
                    help="extra directory whose constexpr names count as compile-time constants")
    ap.add_argument("paths", nargs="+")
    args = ap.parse_args()
    files = hls_files(args.paths)
    consts = set()
    for f in hls_files(args.context) + files:
        consts |= constant_names(blank_preprocessor(blank_comments_and_strings(open(f, errors="replace").read())))
    findings = []
    for f in files:
        findings += check_file(f, consts)
    return report(findings, "check_hls_loops", len(files))


if __name__ == "__main__":
    sys.exit(main())
