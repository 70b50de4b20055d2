#!/usr/bin/env python3
"""Compiles every Python file of the workspace (src/, tests/, tools/, benchmarks/: .py files and
scripts with a python #! line) with the interpreter that runs this script, to catch syntax that
Python 3.8 (ROS Noetic's) does not have: `match`, parenthesised context managers, `except*`...

    python3.8 tools/check_python38.py        # e.g. PYENV_VERSION=3.8.18 python3.8 ...

It checks syntax only (nothing is imported or run). Exit status 0 when every file compiles.
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def python_files():
    for top in ("src", "tests", "tools", "benchmarks"):
        for dirpath, dirnames, filenames in os.walk(os.path.join(ROOT, top)):
            dirnames[:] = [d for d in dirnames if d != "__pycache__"]
            for name in sorted(filenames):
                path = os.path.join(dirpath, name)
                if name.endswith(".py"):
                    yield path
                elif os.access(path, os.X_OK):
                    with open(path, "rb") as f:
                        first = f.readline()
                    if first.startswith(b"#!") and b"python" in first:
                        yield path


def main():
    errors, count = [], 0
    for path in python_files():
        count += 1
        with open(path, encoding="utf-8") as f:
            source = f.read()
        try:
            compile(source, path, "exec", dont_inherit=True)
        except SyntaxError as exc:
            errors.append("%s:%s: %s" % (os.path.relpath(path, ROOT), exc.lineno, exc.msg))
    for line in errors:
        print(line)
    print("%d Python files, %d do not compile with Python %s"
          % (count, len(errors), sys.version.split()[0]))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
