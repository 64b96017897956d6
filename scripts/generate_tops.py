#!/usr/bin/env python3
"""Writes the shipped tops, hls/tops/<name>.{hpp,cpp}, from their rows of hls/tops/shipped_tops.txt and one
template per kind of top (hls/tops/templates/<kind>.{hpp,cpp}.in).

The generated files stay in git so that a vendor flow (or a reader) takes them as they are; the ctest
handoff_tops_generated runs this script with --check, which fails naming every top whose files differ from
what the list and the templates give (or a file of hls/tops that no row produces).

Placeholders: @NAME@, @SCALAR@, @ARCH@ and every size of the row as @Key@; RFM tops add @ARCH_ENUM@; SBA
tops (S tiles, back substitution) add @LANES@ (scalars per 512-bit word), @BLOCK_WORDS@, @TILE_WORDS@,
@CAMERA_WORDS@ and @POINT_WORDS@ (512-bit words of a 9x3 block, a 9x9 tile, a camera's 9 and a point's 12
scalars: ceil(27 / lanes), ...), @RECORD_WORDS@ (words of an observation's Jacobian record, 26 scalars), @POINT_TERM_WORDS@ (of its point
terms, 9),
@STORE_II@ (the right-hand side's clocks per stored word: the entries
of a camera's 9 in one word, min(9, lanes)), @VINV_WORDS@ (words of a 3x3 block), and the loops' clocks
per trip as the memory paces them (memory_paced_ii in hls/fpu/memory_model.hpp, computed here from the
same constants, which the tops static_assert against the kernels' own): @CAMBLOCKS_II@ (the camera
blocks', per observation), @PTBLOCKS_II@ (the point blocks', per term), @TERM_II@ (the back
substitution's, per term), @ERHS_II@ (the right-hand side's, per observation), @Y_II@ (the Y blocks', per
observation) and @VINV_II@ (the inverses', per point); @MEASURED_BITS@ is the width of a measured image
point (two scalars) of the linearisation tops, whose II is their row's TermII; @PCG_PRODUCT_II@ and
@PCG_INVERT_II@ are the PCG top's clocks per tile of its product (a tile's words, or the read-add-write of q
through URAM: 2 + the adder latency + 1, whichever is longer) and per Schur-Jacobi inverse (128).

Usage: generate_tops.py [--list hls/tops/shipped_tops.txt] [--tops-dir DIR] [--check]
"""

import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hls_source_lib as lib  # noqa: E402

SCALAR_BITS = {"float": 32, "double": 64}


def memory_constants(root):
    """The default part's memory and the FPU clock, read from the headers that define them
    (Kc705Memory in hls/fpu/memory_model.hpp, kClockMHz in hls/fpu/fpu_traits.hpp)."""
    mem = open(os.path.join(root, "hls", "fpu", "memory_model.hpp"), encoding="utf-8").read()
    fpu = open(os.path.join(root, "hls", "fpu", "fpu_traits.hpp"), encoding="utf-8").read()
    c = {}
    for name in ("kPeakBytesPerSecond", "kEfficiency", "kGatherEfficiency", "kDramBurstBytes"):
        m = re.search(r"\b%s\s*=\s*([0-9.e]+)" % name, mem)
        if not m:
            raise ValueError("hls/fpu/memory_model.hpp: no %s" % name)
        c[name] = float(m.group(1))
    clocks = set(re.findall(r"\bkClockMHz\s*=\s*([0-9.]+)", fpu))
    if len(clocks) != 1:
        raise ValueError("hls/fpu/fpu_traits.hpp: expected one kClockMHz, found %s" % sorted(clocks))
    c["kClockMHz"] = float(clocks.pop())
    adds = re.findall(r"struct Kintex7Fpu200<(float|double)>\s*\{[^}]*?\bkAddLatency\s*=\s*(\d+)", fpu)
    if sorted(a for a, _ in adds) != ["double", "float"]:
        raise ValueError("hls/fpu/fpu_traits.hpp: expected kAddLatency of Kintex7Fpu200<float> and <double>")
    c["kAddLatency"] = {a: int(v) for a, v in adds}
    return c


def memory_paced_ii(c, min_ii, stream_bytes, gathers):
    """memory_paced_ii of hls/fpu/memory_model.hpp: the largest multiple of min_ii within the DRAM clocks
    of a trip's bytes (stream_bytes in long bursts; gathers, bytes each, in whole DRAM bursts)."""
    burst = int(c["kDramBurstBytes"])
    gathered = sum(-(-g // burst) * burst for g in gathers)
    t = (stream_bytes / c["kEfficiency"] + gathered / c["kGatherEfficiency"]) * c["kClockMHz"] * 1e6 / \
        c["kPeakBytesPerSecond"]
    shares = int(t / min_ii)
    return shares * min_ii if shares > 1 else min_ii


def template_of(top):
    """The template of a top's kind: rfm_lm, sba_stile (arch stile_ii<N>), sba_jacobian, sba_camblocks, sba_ptblocks,
    sba_vinv, sba_yblocks, sba_erhs, sba_backsub or sba_pcg."""
    if top["kernel"] == "rfm":
        return "rfm_lm"
    return {"backsub": "sba_backsub", "erhs": "sba_erhs", "yblocks": "sba_yblocks", "vinv": "sba_vinv",
            "camblocks": "sba_camblocks", "ptblocks": "sba_ptblocks", "jacobian": "sba_jacobian",
            "pcg": "sba_pcg"}.get(top["arch"],
                                                                                                      "sba_stile")


def values_of(top, memory):
    v = {"NAME": top["name"], "SCALAR": top["scalar"], "ARCH": top["arch"]}
    v.update(top["sizes"])
    if top["scalar"] not in SCALAR_BITS:
        raise ValueError("%s: scalar '%s' is not float or double" % (top["name"], top["scalar"]))
    lanes = 512 // SCALAR_BITS[top["scalar"]]
    if top["kernel"] == "rfm":
        v["ARCH_ENUM"] = {"seed": "kSeed", "stream": "kStream"}.get(top["arch"], "")
        if not v["ARCH_ENUM"]:
            raise ValueError("%s: rfm arch '%s' is not seed or stream" % (top["name"], top["arch"]))
    elif top["kernel"] == "sba":
        v["LANES"] = str(lanes)
        v["BLOCK_WORDS"] = str(-(-27 // lanes))
        v["TILE_WORDS"] = str(-(-81 // lanes))
        v["CAMERA_WORDS"] = str(-(-9 // lanes))
        v["POINT_WORDS"] = str(-(-12 // lanes))
        v["STORE_II"] = str(min(9, lanes))
        v["VINV_WORDS"] = str(-(-9 // lanes))
        block, camera, vinv = int(v["BLOCK_WORDS"]), int(v["CAMERA_WORDS"]), int(v["VINV_WORDS"])
        point = -(-3 // lanes)
        c = memory
        v["TERM_II"] = str(memory_paced_ii(c, max(block, camera), 8, [64 * block, 64 * camera]))
        v["ERHS_II"] = str(memory_paced_ii(c, block, 64 * block + 4, [64 * point]))
        v["Y_II"] = str(memory_paced_ii(c, block, 2 * 64 * block + 4, [64 * vinv]))
        v["VINV_II"] = str(memory_paced_ii(c, vinv, 2 * 64 * vinv, []))
        record = -(-26 // lanes)
        v["RECORD_WORDS"] = str(record)
        point_term = -(-9 // lanes)
        v["POINT_TERM_WORDS"] = str(point_term)
        v["CAMBLOCKS_II"] = str(memory_paced_ii(c, max(record, block), 64 * (record + block + point_term), []))
        v["PTBLOCKS_II"] = str(memory_paced_ii(c, point_term, 4, [64 * point_term]))
        tile = int(v["TILE_WORDS"])
        v["PCG_PRODUCT_II"] = str(max(tile, 2 + c["kAddLatency"][top["scalar"]] + 1))
        v["PCG_INVERT_II"] = "128"
        measured = 2 * SCALAR_BITS[top["scalar"]] // 8
        v["MEASURED_BITS"] = str(8 * measured)
        if not re.match(r"stile_ii\d+$|camblocks$|ptblocks$|vinv$|yblocks$|erhs$|backsub$|jacobian$|pcg$", top["arch"]):
            raise ValueError("%s: sba arch '%s' is not stile_ii<N>, jacobian, camblocks, ptblocks, vinv, yblocks, "
                             "erhs, backsub or pcg" %
                             (top["name"], top["arch"]))
    else:
        raise ValueError("%s: kernel '%s' is not rfm or sba" % (top["name"], top["kernel"]))
    return v


def render(template_path, values, name):
    text = open(template_path, encoding="utf-8").read()

    def value(m):
        if m.group(1) not in values:
            raise ValueError("%s: %s has no value for @%s@" % (name, template_path, m.group(1)))
        return values[m.group(1)]

    return re.sub(r"@(\w+)@", value, text)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", default=os.path.join(here, "..", "hls", "tops", "shipped_tops.txt"))
    ap.add_argument("--tops-dir", help="folder of the generated files (default: the list's folder)")
    ap.add_argument("--check", action="store_true", help="compare instead of writing; exit 1 on a difference")
    args = ap.parse_args()
    tops_dir = args.tops_dir or os.path.dirname(os.path.abspath(args.list))
    templates = os.path.join(here, "..", "hls", "tops", "templates")
    try:
        memory = memory_constants(os.path.join(here, ".."))
        wanted = {}
        for top in lib.read_shipped_tops(args.list):
            values = values_of(top, memory)
            for ext in ("hpp", "cpp"):
                path = os.path.join(templates, "%s.%s.in" % (template_of(top), ext))
                wanted["%s.%s" % (top["name"], ext)] = render(path, values, top["name"])
    except (OSError, ValueError) as e:
        print("generate_tops: %s" % e)
        return 2
    problems = []
    for file_name, text in sorted(wanted.items()):
        path = os.path.join(tops_dir, file_name)
        old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
        if old == text:
            continue
        if args.check:
            problems.append("%s differs from what shipped_tops.txt and its template give "
                            "(run scripts/generate_tops.py)" % path if old is not None else
                            "%s is missing (run scripts/generate_tops.py)" % path)
        else:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            print("generate_tops: wrote %s" % path)
    # A generated file that no row produces any more is a top removed from the list but not from the tree.
    for file_name in sorted(os.listdir(tops_dir)):
        path = os.path.join(tops_dir, file_name)
        if file_name in wanted or not os.path.isfile(path):
            continue
        if "Generated by scripts/generate_tops.py" in open(path, encoding="utf-8", errors="replace").read():
            problems.append("%s is not generated by any row of %s" % (path, args.list))
    for p in problems:
        print("generate_tops: " + p)
    if problems:
        return 1
    if args.check:
        print("generate_tops: %d files of %d tops as the list and the templates give them" %
              (len(wanted), len(wanted) // 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
