#!/usr/bin/python3
"""Static m_axi port-demand check: no bundle is asked for more words per clock than it carries.

For every top <name> of LIST it reads TOPS_DIR/<name>.cpp (the INTERFACE pragmas and the extern "C"
signature) and TOPS_DIR/<name>.hpp (the port-demand declarations, docs/vitis_handoff.md "Port demand"):

  constexpr int kAxiBits_<bundle> = <bits>;            data word of the bundle
  constexpr int kAxiWords_<bundle>_<Loop> = <expr>;    words pipelined loop <Loop> moves over it per trip
  constexpr int kAxiII_<bundle>_<Loop> = <expr>;       clocks per trip the loop is asked for

and proves, per top:
  1. every m_axi bundle of the pragmas is declared (width and at least one loop), nothing else is;
  2. the width is a power of two in 8..512 and equals the element width of every port on the bundle
     (builtin types by name; any other type through a static_assert(sizeof(Type) * 8 == ...kAxiBits_<bundle>)
     in the top's .cpp, which the compiler then proves);
  3. loop <Loop> exists under the HLS source directories, is pipelined, and its PIPELINE II resolves to the
     declared II (a literal; or a name: the header's <X> or k<X>, or a 'constexpr int <X> = N;' in the
     loop's file);
  4. words <= II: at most one word per clock per bundle (an AXI4 master moves one data beat per clock per
     channel; reads and writes of a bundle are counted together, which is conservative);
  5. one port per bundle (ports of one bundle read in one region infer no burst), and every m_axi port
     declares latency= (the Vivado IP flow's default is 0; the model's is hls/fpu/memory_model.hpp's, to
     which the tops' static_asserts tie the pragma values);
  6. a header that declares 'constexpr long kDeviceBytes' (the external memory its ports address, which the
     hardware model adds up for the part's DDR) gives the sum over its m_axi ports of depth x the bundle's
     width in bytes, the depths as the pragmas name them.

Usage: check_hls_ports.py --list LIST --tops-dir DIR --hls DIR [--hls DIR ...] [--expect-violation NAME ...]
A top named by --expect-violation must violate point 4 (the check fails if it does not, so the waiver cannot
outlive its fix); its violations are printed as expected. Exit 0: all fit; 1: problems; 2: usage error.
"""

import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hls_source_lib as lib  # noqa: E402

BUILTIN_BITS = {"char": 8, "short": 16, "int": 32, "unsigned": 32, "float": 32, "long long": 64,
                "double": 64, "int8_t": 8, "uint8_t": 8, "int16_t": 16, "uint16_t": 16, "int32_t": 32,
                "uint32_t": 32, "int64_t": 64, "uint64_t": 64}
MAX_BITS = 512  # Kc705Memory::kMaxAxiWordBits (hls/fpu/memory_model.hpp)


def eval_int(expr, consts):
    """Integer value of expr: literals, + - * / ( ) and names of consts (C++ integer division)."""
    tokens = re.findall(r"\d+[lLuU]*|[A-Za-z_]\w*|[-+*/()]|\S", expr)
    out = []
    for tok in tokens:
        if tok.rstrip("lLuU").isdigit():
            out.append(tok.rstrip("lLuU"))
        elif re.match(r"[A-Za-z_]\w*$", tok):
            if tok not in consts:
                raise ValueError("'%s' is not a constexpr int of the header" % tok)
            out.append("(%d)" % consts[tok])
        elif tok in "+-*()":
            out.append(tok)
        elif tok == "/":
            out.append("//")
        else:
            raise ValueError("'%s' is not allowed in a declaration" % tok)
    return int(eval("".join(out), {"__builtins__": {}}, {}))


def header_constants(text):
    """constexpr int (or long) name = expr; in order; returns (values, problems)."""
    consts, problems = {}, []
    for m in re.finditer(r"\bconstexpr\s+(?:int|long)\s+(\w+)\s*=\s*([^;{}]+);", text):
        try:
            consts[m.group(1)] = eval_int(m.group(2), consts)
        except (ValueError, SyntaxError, ZeroDivisionError) as e:
            if m.group(1).startswith("kAxi") or m.group(1) == "kDeviceBytes":
                problems.append("%s: %s" % (m.group(1), e))
    return consts, problems


def type_ident(type_text):
    """Element type of a declaration text without its name: builtin spelling or the last identifier."""
    t = re.sub(r"<[^<>]*>", "", type_text)
    t = re.sub(r"\b(const|volatile|struct|signed|static)\b", " ", t).replace("*", " ").replace("&", " ")
    t = " ".join(t.split())
    if t in BUILTIN_BITS:
        return t
    if t.startswith("unsigned "):
        return t[len("unsigned "):] if t[len("unsigned "):] in BUILTIN_BITS else t
    ids = re.findall(r"[A-Za-z_]\w*", t)
    return ids[-1] if ids else t


def top_params(raw, top):
    """{parameter name: element type text} of the extern "C" definition of top in raw (a source), or None."""
    decls = lib.top_parameter_declarations(raw, top)
    if decls is None:
        return None
    out = {}
    for prm in decls:
        ids = list(re.finditer(r"[A-Za-z_]\w*", prm))
        if ids:
            out[ids[-1].group(0)] = prm[:ids[-1].start()]
    return out


def find_loops(hls_dirs, label):
    """[(path, body_text_until_nested_loop)] of every loop labelled `label` under hls_dirs."""
    found = []
    for path in lib.hls_files(hls_dirs):
        text = lib.blank_comments_and_strings(open(path, encoding="utf-8", errors="replace").read())
        for m in re.finditer(r"(?<![\w:])" + re.escape(label) + r"\s*:(?!:)\s*(for|while|do)\b", text):
            brace = text.find("{", m.end())
            if brace < 0:
                continue
            close = lib.matching_close(text, brace)
            body = text[brace + 1:close if close > 0 else len(text)]
            nested = re.search(r"\b(for|while|do)\b", body)
            found.append((path, text, body[:nested.start()] if nested else body))
    return found


def resolve_ii(value, consts, file_text):
    if value.isdigit():
        return int(value)
    for name in (value, "k" + value):
        if name in consts:
            return consts[name]
    m = re.search(r"\bconstexpr\s+int\s+" + re.escape(value) + r"\s*=\s*(\d+)\s*;", file_text)
    return int(m.group(1)) if m else None


def check_top(name, tops_dir, hls_dirs, problems, violations):
    cpp = os.path.join(tops_dir, name + ".cpp")
    hpp = os.path.join(tops_dir, name + ".hpp")
    for f in (cpp, hpp):
        if not os.path.isfile(f):
            problems.append("%s: %s does not exist" % (name, f))
            return
    craw = open(cpp, encoding="utf-8").read()
    ctext = lib.blank_comments_and_strings(craw)
    htext = lib.blank_comments_and_strings(open(hpp, encoding="utf-8").read())
    bundles, depths = {}, {}
    for _line, prag in lib.logical_pragma_lines(ctext):
        m = re.match(r"\s*HLS\s+interface\b(.*)$", prag, re.I)
        if not m:
            continue
        opts = dict((k.lower(), v) for k, v in re.findall(r"(\w+)\s*=\s*(\S+)", m.group(1)))
        mode = opts.get("mode", (m.group(1).split() or [""])[0]).lower()
        if mode == "m_axi" and "port" in opts:
            bundles.setdefault(opts.get("bundle", "<none>"), []).append(opts["port"])
            depths[opts["port"]] = (opts.get("bundle", "<none>"), opts.get("depth"))
            if "latency" not in opts:
                problems.append("%s: m_axi port %s declares no latency= (the Vivado IP flow schedules for 0, the "
                                "model for kAxiLatency of hls/fpu/memory_model.hpp)" % (name, opts["port"]))
    if not bundles:
        problems.append("%s: no m_axi INTERFACE pragma in %s" % (name, cpp))
        return
    consts, cproblems = header_constants(htext)
    problems.extend("%s: %s: %s" % (name, hpp, p) for p in cproblems)
    params = top_params(craw, name) or {}
    declared_bits = {k[len("kAxiBits_"):]: v for k, v in consts.items() if k.startswith("kAxiBits_")}
    loops = {}
    for k, v in consts.items():
        m = re.match(r"kAxiWords_(.+)_([A-Z][A-Za-z0-9]*)$", k)
        if m:
            loops.setdefault(m.group(1), {})[m.group(2)] = v
    if "kDeviceBytes" in consts:
        want, missing = 0, []
        for port, (b, depth) in sorted(depths.items()):
            d = consts.get(depth) if depth and not depth.isdigit() else (int(depth) if depth else None)
            if d is None or b not in declared_bits:
                missing.append(port)
            else:
                want += d * (declared_bits[b] // 8)
        if missing:
            problems.append("%s: kDeviceBytes: ports %s have no depth or width the header defines" %
                            (name, ", ".join(missing)))
        elif consts["kDeviceBytes"] != want:
            problems.append("%s: kDeviceBytes = %d but the m_axi ports address %d bytes (depth x width)" %
                            (name, consts["kDeviceBytes"], want))
    for b in sorted(set(declared_bits) | set(loops)):
        if b not in bundles:
            problems.append("%s: %s declares bundle %s, which no m_axi pragma of %s names" % (name, hpp, b, cpp))
    for b, ports in sorted(bundles.items()):
        if len(ports) > 1:
            problems.append("%s: bundle %s carries ports %s: ports of one bundle read in one region infer no "
                            "burst (UG1399, AXI Burst Transfers); give each its own bundle" % (name, b, ", ".join(ports)))
        if b not in declared_bits:
            problems.append("%s: bundle %s has no 'constexpr int kAxiBits_%s' in %s" % (name, b, b, hpp))
            continue
        bits = declared_bits[b]
        if bits < 8 or bits > MAX_BITS or bits & (bits - 1):
            problems.append("%s: bundle %s declares %d bits: a power of two from 8 to %d expected" %
                            (name, b, bits, MAX_BITS))
        for port in ports:
            if port not in params:
                problems.append("%s: m_axi port %s is not an argument of the top" % (name, port))
                continue
            ident = type_ident(params[port])
            if ident in BUILTIN_BITS:
                if BUILTIN_BITS[ident] != bits:
                    problems.append("%s: bundle %s declares %d bits but port %s is %s (%d bits)" %
                                    (name, b, bits, port, ident, BUILTIN_BITS[ident]))
                continue
            tied = False
            for m in re.finditer(r"static_assert\s*\(\s*sizeof\s*\(", ctext):
                close = lib.matching_close(ctext, m.end() - 1)
                rest = ctext[close + 1:close + 200]
                r = re.match(r"\s*\*\s*8\s*==\s*(?:\w+::)*kAxiBits_(\w+)\b", rest)
                if r and r.group(1) == b and type_ident(ctext[m.end():close]) == ident:
                    tied = True
            if not tied:
                problems.append("%s: port %s on bundle %s has element type %s: add "
                                "static_assert(sizeof(%s) * 8 == cfg::kAxiBits_%s, ...) to %s" %
                                (name, port, b, ident, ident, b, cpp))
        if not loops.get(b):
            problems.append("%s: bundle %s has no 'kAxiWords_%s_<Loop>' declaration in %s" % (name, b, b, hpp))
            continue
        for loop, words in sorted(loops[b].items()):
            ii_name = "kAxiII_%s_%s" % (b, loop)
            if ii_name not in consts:
                problems.append("%s: %s has no '%s'" % (name, hpp, ii_name))
                continue
            ii = consts[ii_name]
            found = find_loops(hls_dirs, loop)
            if not found:
                problems.append("%s: bundle %s: loop %s is not a labelled loop under %s" %
                                (name, b, loop, ", ".join(hls_dirs)))
                continue
            for path, ftext, body in found:
                pm = re.search(r"#\s*pragma\s+HLS\s+pipeline\b([^\n]*)", body, re.I)
                if not pm:
                    problems.append("%s: bundle %s: loop %s (%s) is not pipelined: declare the pipelined loop "
                                    "that moves the words" % (name, b, loop, path))
                    continue
                iim = re.search(r"\bII\s*=\s*(\w+)", pm.group(1), re.I)
                req = resolve_ii(iim.group(1), consts, ftext) if iim else 1
                if req is None:
                    problems.append("%s: bundle %s: loop %s (%s) asks for II=%s, which the header does not "
                                    "define" % (name, b, loop, path, iim.group(1)))
                elif req != ii:
                    problems.append("%s: bundle %s: %s = %d but loop %s (%s) is pipelined at II=%d" %
                                    (name, b, ii_name, ii, loop, path, req))
            if ii < 1 or words < 0:
                problems.append("%s: %s: II %d and words %d must be >= 1 and >= 0" % (name, b, ii, words))
            elif words > ii:
                violations.append("%s: bundle %s is asked for %d words of %d bits per %d clocks by loop %s "
                                  "(%.3g per clock); it carries 1 per clock" %
                                  (name, b, words, bits, ii, loop, float(words) / ii))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--list", required=True)
    ap.add_argument("--tops-dir", required=True)
    ap.add_argument("--hls", action="append", required=True, help="directory searched for loop labels")
    ap.add_argument("--expect-violation", action="append", default=[])
    args = ap.parse_args()
    try:
        names = [cols[0] for cols in lib.list_rows(args.list)]
    except OSError as e:
        print("check_hls_ports: %s" % e)
        return 2
    problems = []
    if not names:
        problems.append("%s lists no top" % args.list)
    for name in args.expect_violation:
        if name not in names:
            problems.append("--expect-violation %s: not a top of %s" % (name, args.list))
    summary = []
    for name in names:
        violations = []
        check_top(name, args.tops_dir, args.hls, problems, violations)
        if name in args.expect_violation:
            if not violations:
                problems.append("%s: expected to violate its port demand (--expect-violation) but fits: drop "
                                "the waiver" % name)
            for v in violations:
                print("check_hls_ports: expected (waived): " + v)
            summary.append(name + " (waived)")
        else:
            problems.extend(violations)
            summary.append(name)
    for p in problems:
        print("check_hls_ports: " + p)
    if problems:
        return 1
    print("check_hls_ports: %d top(s), every m_axi bundle within one word per clock: %s" %
          (len(names), ", ".join(summary)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
