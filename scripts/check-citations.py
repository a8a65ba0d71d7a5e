#!/usr/bin/env python3
"""Fails when a document or a comment cites a file, or a `docs/X.md, "Heading"`, that does not
exist (docs/design.md, "The repository explains itself"). Also fails on citations of files that
are not in the repository at all (the design notes the project started from).

Scanned: README.md, docs/*.md, src/OVERVIEW.md files, and the comments of C++, GLSL, CMake and
Python/shell files under src, include, shaders, tests, bench, scripts, cmake."""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
PATH = re.compile(r'(?<![\w/.-])((?:docs|src|include|shaders|tests|bench|scripts|cmake|data|python)/'
                  r'[\w./*-]*[\w*])')
HEADING = re.compile(r'(docs/[\w.-]+\.md),?\s+(?:section\s+)?"([^"]+)"')
FORBIDDEN = re.compile(r'(?<![\w/])(DESIGN\.md|DEPENDENCIES\.md|STYLE\.md)')
SOURCE_EXT = {'.h', '.cpp', '.glsl', '.cmake', '.py', '.sh', '.txt'}


def comments(path, text):
    """The comment text of a source file (whole text for prose files)."""
    if path.suffix == '.md':
        return text
    if path.suffix in ('.py', '.sh', '.cmake', '.txt') or path.name == 'CMakeLists.txt':
        return '\n'.join(l[l.index('#'):] for l in text.splitlines() if '#' in l)
    out = []
    for m in re.finditer(r'//[^\n]*|/\*.*?\*/', text, re.S):
        out.append(m.group(0))
    return '\n'.join(out)


def headings(md):
    hs = set()
    for line in md.read_text(encoding='utf-8').splitlines():
        m = re.match(r'#+\s+(.*)', line)
        if m:
            hs.add(m.group(1).strip().strip('`'))
            hs.add(re.sub(r'`', '', m.group(1).strip()))
    return hs


def exists(rel):
    rel = rel.rstrip('.,;:)')
    if '*' in rel or 'NAME' in rel or 'X.md' in rel:
        return True  # a pattern, not a file
    p = ROOT / rel
    if p.exists():
        return True
    # "src/render/ssao_pass.*" style and "src/NAME/" folders are patterns; a build output
    # (build/...) is never cited as a source path.
    return any(ROOT.glob(rel + '*'))


def main():
    files = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
    for top in ('src', 'include', 'shaders', 'tests', 'bench', 'scripts', 'cmake'):
        for p in sorted((ROOT / top).rglob('*')):
            if p.is_file() and (p.suffix in SOURCE_EXT or p.name in ('CMakeLists.txt', 'OVERVIEW.md')):
                if '/data/' in str(p.relative_to(ROOT)) or 'third_party' in str(p):
                    continue
                files.append(p)
    problems = []
    for f in files:
        text = comments(f, f.read_text(encoding='utf-8', errors='replace'))
        rel = f.relative_to(ROOT)
        for m in FORBIDDEN.finditer(text):
            problems.append(f'{rel}: cites {m.group(1)}, which is not in the repository '
                            '(cite docs/design.md)')
        for m in PATH.finditer(text):
            if not exists(m.group(1)):
                problems.append(f'{rel}: cites {m.group(1)}, which does not exist')
        for m in HEADING.finditer(text):
            md = ROOT / m.group(1)
            # A citation may wrap over comment lines; a heading may carry a parenthesis after
            # the words cited ("Bounces" cites "## Bounces (`--bounces N`, ...)").
            cited = re.sub(r'\s+', ' ', m.group(2).replace('//', ' ')).strip().lower()
            if md.exists() and not any(h.lower().startswith(cited) for h in headings(md)):
                problems.append(f'{rel}: cites {m.group(1)}, "{m.group(2)}": no such heading')
    for p in problems:
        print(p)
    print(f'check-citations: {len(files)} files, {len(problems)} broken citations')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
