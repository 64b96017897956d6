#!/usr/bin/python3
"""Runs a checker on a deliberately broken fixture and passes only if the checker REJECTS it for the
expected reason: exit status non-zero AND the combined output matches the given regular expression.

A plain WILL_FAIL would also pass if the checker crashed or the fixture were missing; requiring the
expected message makes "the check fails on the broken example" a real statement.

Usage: check_hls_expect_reject.py REGEX -- COMMAND [ARG...]
"""
import re
import subprocess
import sys


def main():
    if len(sys.argv) < 4 or sys.argv[2] != "--":
        print(__doc__, file=sys.stderr)
        return 2
    pattern, cmd = sys.argv[1], sys.argv[3:]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    out = proc.stdout
    sys.stdout.write(out)
    if proc.returncode == 0:
        print("expect_reject: FAIL: the checker accepted a broken fixture (exit 0)")
        return 1
    if not re.search(pattern, out, re.M):
        print("expect_reject: FAIL: exit %d but no line matches /%s/ (rejected for another reason?)"
              % (proc.returncode, pattern))
        return 1
    print("expect_reject: OK: rejected (exit %d) with the expected message /%s/" % (proc.returncode, pattern))
    return 0


if __name__ == "__main__":
    sys.exit(main())
