#!/usr/bin/env python3
"""Fails when a C++ function outside tests is longer than the limit (issue 12: no god files).

    scripts/check-function-length.py [--max N] [--allow FILE] [--list] [ROOT]

Scans ROOT/src, ROOT/bench and ROOT/shaders (*.cpp, *.h, *.glsl) and prints every function whose
body spans more than N lines (default 120), counted from the line of its name to its closing
brace, then exits 1; exits 0 when there is none. --list prints every function with its length,
longest first. tests/ and third_party/ are not scanned: a test's body is its specification.

--allow FILE names known long functions still to be split, one per line as
"PATH FUNCTION LINES" (# comments): each may stay as long as it is, but not grow, and an entry
that is no longer needed (the function was split, renamed or removed) fails too, so the list only
shrinks.

The scanner is a small brace matcher, not a C++ parser: comments, string and character literals
are blanked first, then every `{` opened at namespace, class or file scope whose header (the text
since the previous `;`, `{` or `}`) has a parameter list and is not a control statement, a type
or a namespace counts as a function body. Lambdas and local classes count towards the function
that holds them, which is what a reader sees.
"""

import argparse
import os
import re
import sys

SCAN_DIRS = ("src", "bench", "shaders")
EXTENSIONS = (".cpp", ".h", ".glsl")
NOT_FUNCTION = re.compile(
    r"^\s*(?:template\s*<.*>\s*)?(?:namespace|class|struct|union|enum|extern\s+\"C\")\b", re.S
)
CONTROL = re.compile(r"\b(?:if|for|while|switch|catch|do|else)\s*(?:\(|$)")
NAME_BEFORE_PARAMS = re.compile(r"([A-Za-z_~][A-Za-z_0-9:<>~]*(?:\s*operator\s*\S+)?)\s*\(")


def blank_comments_and_literals(text):
    """The text with comments and literals replaced by spaces (newlines kept, so lines count)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append('""' + re.sub(r"[^\n]", " ", text[i + 2 : j]))
            i = j
        elif c in "\"'":
            # A digit separator (1'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def is_function_header(header):
    h = header.strip()
    if "(" not in h or NOT_FUNCTION.match(h):
        return False
    if h.startswith("#"):
        return False
    first_paren = h.index("(")
    if CONTROL.search(h[: first_paren + 1]):
        return False
    # `x = [..](..) {` (a lambda at namespace scope) and `T x{...}` initializers are not functions.
    if "=" in h[:first_paren] and "operator" not in h[:first_paren]:
        return False
    return NAME_BEFORE_PARAMS.search(h) is not None


def functions_in(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = blank_comments_and_literals(f.read())
    # Preprocessor lines (macros with braces, #include) are not code the scanner should match.
    text = re.sub(r"(?m)^[ \t]*#.*(?:\\\n.*)*", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    found = []
    stack = []  # per open brace: 'scope' (namespace/class/file-level block) or 'body'
    header_start = 0
    line = 1
    line_of = []  # line number at each index, computed lazily below
    for i, c in enumerate(text):
        line_of.append(line)
        if c == "\n":
            line += 1
        if c == ";":
            header_start = i + 1
        elif c == "{":
            in_body = any(kind[0] == "body" for kind in stack)
            header = text[header_start:i]
            if not in_body and is_function_header(header):
                # The function starts at the line of its name: skip leading blank lines.
                offset = len(header) - len(header.lstrip())
                m = NAME_BEFORE_PARAMS.search(header)
                name = m.group(1).strip() if m else "?"
                stack.append(("body", header_start + offset, name))
            else:
                stack.append(("scope", i, ""))
            header_start = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "body" and not any(k[0] == "body" for k in stack):
                    first = line_of[start] if start < len(line_of) else line
                    found.append((name, first, line - first + 1))
            header_start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", nargs="?", default=os.path.join(os.path.dirname(__file__), ".."))
    ap.add_argument("--max", type=int, default=120, help="longest allowed function, in lines")
    ap.add_argument("--list", action="store_true", help="print every function, longest first")
    ap.add_argument("--allow", help="file of known long functions (PATH FUNCTION LINES)")
    args = ap.parse_args()
    allowed = {}
    if args.allow:
        with open(args.allow, encoding="utf-8") as f:
            for number, raw in enumerate(f, 1):
                line = raw.split("#", 1)[0].strip()
                if not line:
                    continue
                parts = line.split()
                if len(parts) != 3 or not parts[2].isdigit():
                    print(f"{args.allow}:{number}: expected 'PATH FUNCTION LINES', got '{line}'")
                    return 2
                allowed[(parts[0], parts[1])] = int(parts[2])
    root = os.path.abspath(args.root)
    results = []
    for d in SCAN_DIRS:
        for dirpath, _, files in os.walk(os.path.join(root, d)):
            for name in sorted(files):
                if name.endswith(EXTENSIONS):
                    path = os.path.join(dirpath, name)
                    for fn, first, length in functions_in(path):
                        results.append((length, os.path.relpath(path, root), first, fn))
    if not results:
        print(f"check-function-length: no functions found under {root} (wrong folder?)")
        return 2
    results.sort(reverse=True)
    if args.list:
        for length, path, first, fn in results:
            print(f"{length:5d}  {path}:{first}  {fn}")
        return 0
    long_ones = [r for r in results if r[0] > args.max]
    failures = 0
    used = set()
    for length, path, first, fn in long_ones:
        limit = allowed.get((path, fn))
        if limit is not None:
            used.add((path, fn))
            if length <= limit:
                print(f"{path}:{first}: {fn} is {length} lines (known, allowed {limit})")
                continue
            print(f"{path}:{first}: {fn} grew to {length} lines (allowed {limit}): split it")
        else:
            print(f"{path}:{first}: {fn} is {length} lines (limit {args.max}): split it into "
                  "named steps")
        failures += 1
    for key in sorted(set(allowed) - used):
        print(f"{args.allow}: '{key[0]} {key[1]}' is no longer over {args.max} lines (or gone): "
              "remove it from the list")
        failures += 1
    print(f"check-function-length: {len(results)} functions, {len(long_ones)} over {args.max} "
          f"lines, {failures} failing")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
