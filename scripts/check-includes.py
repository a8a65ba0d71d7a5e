#!/usr/bin/env python3
"""Fails when an #include under src/ breaks the module matrix (cmake/module-matrix.txt): a module
includes the headers of only the modules listed for it (docs/design.md, "Architecture")."""
import pathlib
import re
import sys

ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()


def matrix():
    allowed = {}
    for line in (ROOT / 'cmake' / 'module-matrix.txt').read_text().splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        name, _, deps = line.partition(':')
        allowed[name.strip()] = set(deps.split()) | {name.strip()}
    return allowed


def main():
    allowed = matrix()
    problems = []
    include = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
    for path in sorted((ROOT / 'src').rglob('*')):
        if path.suffix not in ('.h', '.cpp'):
            continue
        module = path.relative_to(ROOT / 'src').parts[0]
        if module not in allowed:
            problems.append(f'src/{module}/ is not in cmake/module-matrix.txt')
            continue
        for m in include.finditer(path.read_text(encoding='utf-8', errors='replace')):
            target = m.group(1)
            first = target.split('/', 1)[0]
            if first in ('shaders', 'meridian') or '/' not in target:
                continue  # shared headers, the engine header, same-folder includes
            if first in allowed and first not in allowed[module]:
                problems.append(f'{path.relative_to(ROOT)}: includes "{target}", but {module} may '
                                f'not use {first} (cmake/module-matrix.txt)')
            elif first not in allowed and (ROOT / 'src' / first).is_dir():
                problems.append(f'{path.relative_to(ROOT)}: includes "{target}" of a module '
                                'missing from cmake/module-matrix.txt')
    for p in problems:
        print(p)
    print(f'check-includes: {len(problems)} includes outside the module matrix')
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())
