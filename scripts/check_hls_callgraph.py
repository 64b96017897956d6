#!/usr/bin/python3
"""Compiles one top with GCC's -fcallgraph-info and checks its call graph and stack.

What it proves, for the functions reachable from the top:
  * no recursion: the call graph has no cycle (HLS tools cannot synthesize a call stack);
  * no indirect calls (function pointers, virtual dispatch);
  * no variable-length arrays or alloca: every frame is "static" or "dynamic,bounded" with 0 dynamic
    objects (GCC's -fcallgraph-info=su,da), backed by -Wvla and -Wstack-usage (which reports "stack usage
    might be unbounded") as errors in the compile itself;
  * a bounded static stack: every frame is <= the bound (-Wstack-usage=BOUND -Werror) and so is the sum of
    frames along the deepest call path (computed here from the .ci file, since the graph is acyclic);
  * calls leave the compiled unit only for functions a vendor tool maps to hardware itself (the C math
    library and memcpy/memset/memmove); anything else (malloc, operator new, printf, __cxa_*) is reported.

The compile uses -O0 so that no call is inlined away: recursion hidden by inlining or tail-call
elimination at -O2 is still seen. Frame sizes at -O0 are an upper bound of the optimised ones.

Usage: check_hls_callgraph.py --cxx G++ --top NAME --stack-bound BYTES --work DIR SOURCE [-- CXXFLAGS...]
Exit 0: all checks pass; 1: a check failed (each problem printed); 2: usage or compile error.
"""

import argparse
import os
import re
import subprocess
import sys

ALLOWED_EXTERNAL = re.compile(
    r"^(?:std::)?(?:sqrt|sqrtf|sqrtl|fabs|fabsf|fabsl|abs|exp|expf|log|logf|log1p|log1pf|pow|powf|sin|sinf|cos|"
    r"cosf|atan2|atan2f|hypot|hypotf|fmin|fminf|fmax|fmaxf|floor|floorf|ceil|ceilf|copysign|copysignf|"
    r"memcpy|memset|memmove|__builtin_\w+)$")


def parse_vcg(path):
    nodes, edges = {}, []
    text = open(path, encoding="utf-8", errors="replace").read()
    for m in re.finditer(r'node:\s*\{\s*title:\s*"([^"]*)"(?:\s*label:\s*"([^"]*)")?', text):
        nodes[m.group(1)] = m.group(2)
    for m in re.finditer(r'edge:\s*\{\s*sourcename:\s*"([^"]*)"\s*targetname:\s*"([^"]*)"', text):
        edges.append((m.group(1), m.group(2)))
    return nodes, edges


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cxx", required=True)
    ap.add_argument("--top", required=True)
    ap.add_argument("--stack-bound", type=int, required=True)
    ap.add_argument("--work", required=True, help="directory for the object and .ci files")
    ap.add_argument("source")
    ap.add_argument("cxxflags", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    flags = [f for f in args.cxxflags if f != "--"]
    os.makedirs(args.work, exist_ok=True)
    obj = os.path.join(args.work, args.top + ".o")
    ci = os.path.join(args.work, args.top + ".ci")
    if os.path.exists(ci):
        os.remove(ci)
    cmd = [args.cxx] + flags + ["-O0", "-fcallgraph-info=su,da", "-Wstack-usage=%d" % args.stack_bound,
                                "-Werror", "-c", args.source, "-o", obj]
    print(" ".join(cmd))
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if proc.stdout:
        print(proc.stdout, end="")
    if proc.returncode != 0:
        print("check_hls_callgraph: %s: the strict compile failed (see the diagnostics above)" % args.top)
        return 1 if re.search(r"stack usage|variable length array|\[-Werror", proc.stdout) else 2
    if not os.path.exists(ci):
        print("check_hls_callgraph: the compiler wrote no %s (GCC >= 10 needed for -fcallgraph-info)" % ci)
        return 2
    nodes, edges = parse_vcg(ci)
    if args.top not in nodes:
        print("check_hls_callgraph: top '%s' is not defined in %s (extern \"C\" name expected)" %
              (args.top, args.source))
        return 1
    succ = {}
    for s, t in edges:
        succ.setdefault(s, []).append(t)

    problems = []
    frame = {}
    for name, label in nodes.items():
        if label is None:
            continue
        lines = label.split("\\n")
        pretty = lines[0]
        m = re.search(r"(\d+) bytes \(([^)]*)\)", label)
        if m:
            frame[name] = int(m.group(1))
            # "static": fixed frame. "dynamic,bounded": the frame also moves the stack pointer by bounded
            # amounts (at -O0, outgoing arguments pushed for calls with many parameters). "dynamic" alone
            # means an unbounded adjustment: a VLA or alloca.
            if m.group(2) not in ("static", "dynamic,bounded"):
                problems.append("%s: stack frame is %s (%s bytes): a VLA or alloca" % (pretty, m.group(2), m.group(1)))
        d = re.search(r"(\d+) dynamic objects?", label)
        if d and int(d.group(1)) > 0:
            problems.append("%s: %s dynamic stack object(s) (VLA or alloca)" % (pretty, d.group(1)))

    def pretty_of(n):
        lab = nodes.get(n)
        return lab.split("\\n")[0] if lab else n

    # Iterative DFS from the top: colours find back edges (cycles); memoised deepest stack per node.
    WHITE, GREY, BLACK = 0, 1, 2
    colour, depth, best_child = {}, {}, {}
    reachable = set()
    stack = [(args.top, iter(succ.get(args.top, [])))]
    colour[args.top] = GREY
    path = [args.top]
    while stack:
        node, it = stack[-1]
        child = next(it, None)
        if child is None:
            stack.pop()
            path.pop()
            colour[node] = BLACK
            reachable.add(node)
            deepest, arg = 0, None
            for c in succ.get(node, []):
                if depth.get(c, 0) > deepest:
                    deepest, arg = depth[c], c
            depth[node] = frame.get(node, 0) + deepest
            best_child[node] = arg
            continue
        c = colour.get(child, WHITE)
        if c == GREY:
            cyc = path[path.index(child):] + [child]
            problems.append("recursion: " + " -> ".join(pretty_of(n) for n in cyc))
        elif c == WHITE:
            colour[child] = GREY
            path.append(child)
            stack.append((child, iter(succ.get(child, []))))

    for n in sorted(reachable):
        if "indirect" in n.lower():
            problems.append("indirect call (function pointer or virtual) reached from %s" % args.top)
        elif nodes.get(n) is None or n not in frame:
            # Declared but not defined in this unit: an external function.
            bare = re.sub(r"^.*:", "", n)
            pretty = pretty_of(n)
            if not (ALLOWED_EXTERNAL.match(bare) or ALLOWED_EXTERNAL.match(pretty)):
                problems.append("calls external function '%s' (not synthesizable from this source)" % pretty)

    worst = []
    n = args.top
    while n is not None:
        worst.append(n)
        n = best_child.get(n)
    total = depth.get(args.top, 0)
    print("check_hls_callgraph: %s: %d functions reachable, deepest stack path %d bytes (bound %d):" %
          (args.top, len(reachable), total, args.stack_bound))
    for n in worst:
        print("    %6d  %s" % (frame.get(n, 0), pretty_of(n)))
    if total > args.stack_bound:
        problems.append("deepest call path needs %d bytes of stack, above the bound %d" % (total, args.stack_bound))
    problems = list(dict.fromkeys(problems))  # one line per distinct problem, in order found
    for p in problems:
        print("check_hls_callgraph: %s: %s" % (args.top, p))
    if problems:
        return 1
    print("check_hls_callgraph: %s: no recursion, no VLA/alloca, static stack within bound" % args.top)
    return 0


if __name__ == "__main__":
    sys.exit(main())
