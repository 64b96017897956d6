"""Shared lexing helpers for the scripts/check_hls_*.py checkers (stdlib only).

The checkers do not parse C++; they work on a "blanked" copy of each file in which comments, string and
character literals are replaced by spaces (newlines kept), so offsets and line numbers stay those of the
original file while keywords inside comments or strings can never match.
"""

import os
import re
import sys


def list_rows(path):
    """The rows of a list of tops (hls/tops/shipped_tops.txt or a test's list): the white-space separated
    columns of each line, '#' starting a comment, blank lines skipped."""
    for line in open(path, encoding="utf-8"):
        line = line.split("#", 1)[0].strip()
        if line:
            yield line.split()


def read_shipped_tops(path):
    """The rows of hls/tops/shipped_tops.txt: dicts with name, kernel, arch, scalar, sizes (a dict of
    strings), stack_bytes (int) and parts (a list of kc705 / u55c). Raises ValueError naming the line when a
    row has not seven columns or names another part."""
    tops = []
    for cols in list_rows(path):
        if len(cols) != 7:
            raise ValueError("%s: '%s': 7 columns expected" % (path, " ".join(cols)))
        parts = cols[6].split(",")
        if not parts or any(p not in ("kc705", "u55c") for p in parts):
            raise ValueError("%s: '%s': parts must be kc705, u55c or both" % (path, " ".join(cols)))
        sizes = dict(kv.split("=", 1) for kv in cols[4].split(","))
        tops.append({"name": cols[0], "kernel": cols[1], "arch": cols[2], "scalar": cols[3], "sizes": sizes,
                     "stack_bytes": int(cols[5]), "parts": parts})
    return tops


def blank_comments_and_strings(text):
    """Returns text with comments and string/char literals replaced by spaces (newlines are kept)."""
    out = list(text)
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        nxt = text[i + 1] if i + 1 < n else ""
        if c == "/" and nxt == "/":
            j = text.find("\n", i)
            j = n if j < 0 else j
            for k in range(i, j):
                out[k] = " "
            i = j
        elif c == "/" and nxt == "*":
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            for k in range(i, j):
                if out[k] != "\n":
                    out[k] = " "
            i = j
        elif c == '"' or c == "'":
            # Raw strings are not used in hls/; a plain scan with escapes is enough here.
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            for k in range(i, min(j + 1, n)):
                if out[k] != "\n":
                    out[k] = " "
            i = j + 1
        else:
            i += 1
    return "".join(out)


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def matching_close(text, open_pos):
    """Offset of the bracket closing text[open_pos] (one of ( [ {), or -1."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    opener = text[open_pos]
    closer = pairs[opener]
    depth = 0
    for k in range(open_pos, len(text)):
        ch = text[k]
        if ch == opener:
            depth += 1
        elif ch == closer:
            depth -= 1
            if depth == 0:
                return k
    return -1


def split_top_level(s, sep, opening="([{", closing=")]}"):
    """Splits s at sep where no bracket of `opening` is open (angle brackets only when the caller names
    them: in expressions '<' is mostly a comparison)."""
    depth, part, parts = 0, "", []
    for ch in s:
        if ch in opening:
            depth += 1
        elif ch in closing:
            depth -= 1
        if ch == sep and depth <= 0:
            parts.append(part)
            part = ""
        else:
            part += ch
    parts.append(part)
    return parts


def top_parameter_declarations(raw, top):
    """The parameter declarations of the extern "C" definition of top in raw (a source file), each without
    its array bounds and surrounding blanks, or None when raw only declares it or does not name it. The
    match is on raw (the "C" of extern "C" is a string); brackets are counted on the blanked copy."""
    text = blank_comments_and_strings(raw)
    for m in re.finditer(r'extern\s+"C"\s+[\w:\s\*&]*?\b' + re.escape(top) + r"\s*\(", raw):
        close = matching_close(text, m.end() - 1)
        if close < 0 or not text[close + 1:].lstrip().startswith("{"):
            continue
        params = split_top_level(text[m.end():close], ",", "[(<", "])>")
        return [re.sub(r"\[.*$", "", prm.strip(), flags=re.S) for prm in params]
    return None


def logical_pragma_lines(raw_text):
    """Yields (line_number, pragma_text) for every '#pragma' directive, joining backslash continuations.

    raw_text must already have comments blanked; the text returned starts after the word 'pragma'."""
    lines = raw_text.split("\n")
    i = 0
    while i < len(lines):
        start = i
        line = lines[i]
        while line.rstrip().endswith("\\") and i + 1 < len(lines):
            i += 1
            line = line.rstrip()[:-1] + " " + lines[i]
        m = re.match(r"\s*#\s*pragma\b(.*)$", line)
        if m:
            yield start + 1, m.group(1)
        i += 1


def hls_files(paths, exts=(".hpp", ".h", ".cpp", ".cc")):
    """Expands directories into the sorted list of source files below them."""
    result = []
    for p in paths:
        if os.path.isdir(p):
            for root, _dirs, files in os.walk(p):
                for f in files:
                    if f.endswith(exts):
                        result.append(os.path.join(root, f))
        elif os.path.isfile(p):
            result.append(p)
        else:
            print("error: no such file or directory: %s" % p, file=sys.stderr)
            sys.exit(2)
    return sorted(result)


def report(findings, what, checked):
    """Prints findings as 'file:line: message' and returns the process exit code."""
    for f in findings:
        print(f)
    if findings:
        print("%s: %d problem(s) in %d file(s) checked" % (what, len(findings), checked), file=sys.stderr)
        return 1
    print("%s: %d file(s) checked, no problem" % (what, checked))
    return 0
