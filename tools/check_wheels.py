#!/usr/bin/env python3
"""Proves that each target's pinned Python requirements resolve to binary wheels, without the
target hardware: one `pip download --only-binary=:all:` per target, for that target's Python
version, CPU and C library, with dependencies (a pin whose dependencies do not resolve is no
pin), into a temporary folder that is deleted afterwards.

    python3 tools/check_wheels.py            # the robot targets, one line each: OK or FAIL + why
    python3 tools/check_wheels.py --pc       # also the PC/simulator profile (requirements.txt)
    python3 tools/check_wheels.py --keep DIR # keep the downloaded wheels in DIR

Exit status 0 when every target is OK. Needs network access to the package index.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (name, python version, CPU, glibc of the target OS, requirements file)
ROBOT_TARGETS = (
    ("debian12-py3.11-aarch64", "3.11", "aarch64", (2, 36), "requirements-robot.txt"),
    ("debian12-py3.11-x86_64", "3.11", "x86_64", (2, 36), "requirements-robot.txt"),
    ("noetic-py3.8-aarch64", "3.8", "aarch64", (2, 31), "requirements-noetic-py38.txt"),
    ("noetic-py3.8-x86_64", "3.8", "x86_64", (2, 31), "requirements-noetic-py38.txt"),
)
PC_TARGETS = (
    ("pc-py3.11-x86_64", "3.11", "x86_64", (2, 36), "requirements.txt"),
)


def platform_tags(cpu, glibc):
    """Every manylinux tag a system with this glibc accepts (pip does not widen one tag itself)."""
    major, minor = glibc
    tags = ["manylinux_%d_%d_%s" % (major, m, cpu) for m in range(minor, 16, -1)]
    tags.append("manylinux2014_%s" % cpu)
    if cpu == "x86_64":
        tags += ["manylinux2010_x86_64", "manylinux1_x86_64"]
    return tags


def pip_download_command(python_version, cpu, glibc, requirements, dest):
    abi = "cp" + python_version.replace(".", "")
    cmd = [sys.executable, "-m", "pip", "download", "--disable-pip-version-check",
           "--no-input", "--progress-bar", "off", "--only-binary=:all:",
           "--implementation", "cp", "--python-version", python_version, "--abi", abi,
           "--dest", dest, "-r", requirements]
    for tag in platform_tags(cpu, glibc):
        cmd += ["--platform", tag]
    return cmd


def reason_of_failure(output):
    """The line of pip's output that says why (the last ERROR line), shortened."""
    errors = [line.strip() for line in output.splitlines() if line.strip().startswith("ERROR")]
    text = errors[-1] if errors else (output.strip().splitlines() or ["pip failed"])[-1]
    return text[:200]


def wheel_names(folder):
    return sorted(name for name in os.listdir(folder) if name.endswith(".whl"))


def check_target(name, python_version, cpu, glibc, requirements, workdir, timeout_s):
    dest = os.path.join(workdir, name)
    os.makedirs(dest, exist_ok=True)
    req_path = os.path.join(ROOT, requirements)
    cmd = pip_download_command(python_version, cpu, glibc, req_path, dest)
    start = time.monotonic()
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return False, "pip download took more than %d s" % timeout_s, time.monotonic() - start
    elapsed_s = time.monotonic() - start
    if proc.returncode != 0:
        return False, reason_of_failure(proc.stdout), elapsed_s
    wheels = wheel_names(dest)
    pins = [re.split(r"-", w)[0] + "==" + re.split(r"-", w)[1] for w in wheels]
    return True, "%d wheels: %s" % (len(wheels), ", ".join(pins)), elapsed_s


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pc", action="store_true", help="also check requirements.txt (PC profile)")
    ap.add_argument("--keep", metavar="DIR", help="download into DIR and keep the wheels")
    ap.add_argument("--timeout-s", type=int, default=600, help="per target (default 600)")
    args = ap.parse_args(argv)
    targets = ROBOT_TARGETS + (PC_TARGETS if args.pc else ())
    workdir = args.keep or tempfile.mkdtemp(prefix="check_wheels-")
    failures = 0
    try:
        for name, version, cpu, glibc, requirements in targets:
            ok, detail, elapsed_s = check_target(name, version, cpu, glibc, requirements,
                                                 workdir, args.timeout_s)
            failures += 0 if ok else 1
            print("%-4s %-24s %-29s glibc %d.%d  %5.1f s  %s"
                  % ("OK" if ok else "FAIL", name, requirements, glibc[0], glibc[1], elapsed_s,
                     detail))
            sys.stdout.flush()
    finally:
        if not args.keep:
            shutil.rmtree(workdir, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
