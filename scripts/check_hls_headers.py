#!/usr/bin/python3
"""Checks what hls/ sources include and a few constructs no compiler flag rejects on its own.

  * '#include <...>' may name only the standard headers HLS front ends accept for this project:
    <cmath>, <cstdint>, <type_traits>, <limits> (project rule, docs/vitis_handoff.md);
  * '#include "..."' must name an existing file below the include root that lives in hls/ (kernels never
    include host, testbench or third-party code);
  * no 'virtual', no 'new' / 'delete' expressions, no malloc/calloc/realloc/free/alloca calls, no 'goto'.
    (-fno-exceptions and -fno-rtti in the strict translation units reject throw/try/typeid/dynamic_cast;
    -Wvla rejects variable-length arrays.)

Usage: check_hls_headers.py --root REPO_ROOT PATH...    (exit 0: clean, 1: findings, 2: usage error)
"""

import argparse
import os
import re
import sys

sys.dont_write_bytecode = True  # keep scripts/ free of __pycache__
from hls_source_lib import blank_comments_and_strings, hls_files, line_of, report

ALLOWED_SYSTEM = {"cmath", "cstdint", "type_traits", "limits"}

FORBIDDEN = [
    (re.compile(r"\bvirtual\b"), "virtual functions are not synthesizable (no vtables in hardware)"),
    (re.compile(r"(?<![=\w])\s*\bnew\b(?!\s*\()|\bnew\s+[A-Za-z_(]"), "'new' allocates from the heap"),
    (re.compile(r"\bdelete\b(?!\s*;)"), "'delete' frees heap memory"),
    (re.compile(r"\b(?:std::)?(malloc|calloc|realloc|free|alloca|__builtin_alloca)\s*\("),
     "heap or stack allocation call"),
    (re.compile(r"\bgoto\b"), "goto breaks the structured control flow HLS schedules"),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", required=True, help="include root (the repository root for hls/)")
    ap.add_argument("paths", nargs="+")
    args = ap.parse_args()
    files = hls_files(args.paths)
    findings = []
    for path in files:
        raw = open(path, encoding="utf-8", errors="replace").read()
        code = blank_comments_and_strings(raw)
        for m in re.finditer(r"^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"\n]+)[>\"]", raw, re.M):
            if code[m.start():m.end()].strip() == "":
                continue  # inside a comment
            line = line_of(raw, m.start())
            kind, name = m.group(1), m.group(2).strip()
            if kind == "<":
                if name not in ALLOWED_SYSTEM:
                    findings.append("%s:%d: #include <%s> is not allowed in hls/ (only <%s>)" %
                                    (path, line, name, ">, <".join(sorted(ALLOWED_SYSTEM))))
            else:
                target = os.path.join(args.root, name)
                if not name.startswith("hls/"):
                    findings.append("%s:%d: #include \"%s\": kernels include only hls/ headers, as \"hls/<area>/<file>\""
                                    % (path, line, name))
                elif not os.path.isfile(target):
                    findings.append("%s:%d: #include \"%s\": no such file below %s" % (path, line, name, args.root))
        no_pp = re.sub(r"^[ \t]*#.*$", "", code, flags=re.M)
        for rx, why in FORBIDDEN:
            for m in rx.finditer(no_pp):
                text = no_pp[m.start():m.end()].strip()
                if text == "delete" and re.search(r"=\s*$", no_pp[max(0, m.start() - 20):m.start()]):
                    continue  # '= delete' of a special member
                findings.append("%s:%d: '%s': %s" % (path, line_of(no_pp, m.start()), text, why))
    return report(findings, "check_hls_headers", len(files))


if __name__ == "__main__":
    sys.exit(main())
