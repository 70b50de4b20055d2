#!/usr/bin/env python3
"""The workspace test runner: every pytest suite under tests/ and every rostest of every package.

Run it through `make test` (which sets up the workspace and sources it). It exits non-zero when
any test fails, errors or times out, and also when no test ran at all. The last line it prints is
"N passed, N failed"; the lines just above it name every failed test. Logs of each rostest go to
artifacts/test_results/.

A test that fails is run once more (these are real-time tests with real processes on a shared,
noisy machine). If it passes then, it counts as passed but is printed as "FLAKY: ..." and both
logs are kept; a test that fails twice fails the run. --no-rerun turns this off.

Examples:
    tests/run_all.py                         # everything
    tests/run_all.py --no-rostest            # only the pytest suites
    tests/run_all.py -k line_follow          # only rostests whose file name contains line_follow
"""
import argparse
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# MORBOT_TEST_RESULTS: another folder for a second suite (tools/run_tests.sh --robot).
ARTIFACTS = os.environ.get("MORBOT_TEST_RESULTS") or os.path.join(ROOT, "artifacts", "test_results")

_SUMMARY_RE = {
    "tests": re.compile(r"^\s*\*\s*TESTS:\s*(\d+)", re.M),
    "errors": re.compile(r"^\s*\*\s*ERRORS:\s*(\d+)", re.M),
    "failures": re.compile(r"^\s*\*\s*FAILURES:\s*(\d+)", re.M),
}


def run_group(cmd, log_path, timeout_s, env):
    """Run cmd in its own process group, log its output, kill the whole group at the end."""
    with open(log_path, "w") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                cwd=ROOT, start_new_session=True)
        timed_out = False
        try:
            rc = proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            timed_out = True
            rc = -1
        # Whatever the test left behind (nodes, masters) goes with its process group.
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                break
            time.sleep(0.5 if sig != signal.SIGKILL else 0)
        if timed_out:
            proc.wait()
    with open(log_path) as log:
        return rc, timed_out, log.read()


def _pytest_once(cmd, junit, log_name, timeout_s, env):
    """One pytest run: (passed, failed, names of the failed test cases, whether it was whole).

    "Whole" means every failure is a named test case (no time-out, crash or collection error),
    which is what a --last-failed re-run can retry."""
    if os.path.exists(junit):
        os.remove(junit)
    rc, timed_out, out = run_group(cmd + ["--junitxml", junit], os.path.join(ARTIFACTS, log_name),
                                   timeout_s, env)
    tail = out.strip().splitlines()[-25:]
    print("\n".join("   " + line for line in tail), flush=True)
    passed = failed = 0
    names = []
    if os.path.exists(junit):
        suite = ET.parse(junit).getroot()
        suites = [suite] if suite.tag == "testsuite" else list(suite)
        for s in suites:
            total = int(s.get("tests", 0))
            bad = int(s.get("failures", 0)) + int(s.get("errors", 0))
            skipped = int(s.get("skipped", 0))
            failed += bad
            passed += total - bad - skipped
            for case in s.iter("testcase"):
                problem = case.find("failure")
                if problem is None:
                    problem = case.find("error")
                if problem is not None:
                    first = (problem.get("message") or "").strip().splitlines()[:1]
                    names.append("pytest %s::%s  %s" % (case.get("classname"), case.get("name"),
                                                        first[0][:200] if first else ""))
    whole = not timed_out and (failed > 0 or rc in (0, 5))
    if timed_out:
        print("   pytest TIMED OUT after %d s" % timeout_s)
        failed += 1
    elif rc not in (0, 5) and failed == 0:
        failed = 1  # pytest itself failed (collection error, crash)
    if failed and not names:
        names.append("pytest (rc %s, see artifacts/test_results/%s)" % (rc, log_name))
    return passed, failed, names, whole


def run_pytest(dirs, env, timeout_s, extra_args, cache_dir, rerun=True):
    """Returns (passed, failed, failed names, flaky names).

    Tests that fail are run once more (pytest --last-failed); one that passes then counts as
    passed but is listed as FLAKY, so a real regression (fails twice) still fails the run."""
    cmd = [sys.executable, "-m", "pytest", "-q", "-o", "cache_dir=" + cache_dir] + extra_args
    print("== pytest " + " ".join(os.path.relpath(d, ROOT) for d in dirs), flush=True)
    passed, failed, names, whole = _pytest_once(
        cmd + dirs, os.path.join(ARTIFACTS, "pytest.xml"), "pytest.log", timeout_s, env)
    if not (rerun and failed and whole):
        return passed, failed, names, []
    print("== pytest: re-running the %d failed test(s) once" % failed, flush=True)
    p2, f2, names2, _ = _pytest_once(
        cmd + ["--last-failed", "--last-failed-no-failures", "none"] + dirs,
        os.path.join(ARTIFACTS, "pytest-rerun.xml"), "pytest-rerun.log", timeout_s, env)
    flaky = [n for n in names if n.split("  ")[0] not in {m.split("  ")[0] for m in names2}]
    if f2 == 0 and p2 == 0:
        return passed, failed, names, []  # the re-run ran nothing: keep the first verdict
    return passed + p2, f2, names2, flaky


def parse_rostest_summary(out):
    counts = {}
    for key, rx in _SUMMARY_RE.items():
        found = rx.findall(out)
        counts[key] = int(found[-1]) if found else None
    return counts


def run_rostest(path, env, timeout_s, rerun=True):
    """Returns (passed, failed, failed names, flaky names). A rostest that fails is run once
    more; when it passes then, it counts as passed and is listed as FLAKY."""
    passed, bad, names = _rostest_once(path, env, timeout_s, "")
    if not (bad and rerun):
        return passed, bad, names, []
    passed2, bad2, names2 = _rostest_once(path, env, timeout_s, "-rerun")
    if bad2:
        return passed2, bad2, names2, []
    return passed2, 0, [], [names[0] + " (passed when re-run)"]


def _rostest_once(path, env, timeout_s, suffix):
    name = os.path.splitext(os.path.basename(path))[0]
    pkg = os.path.basename(os.path.dirname(os.path.dirname(path)))
    log_path = os.path.join(ARTIFACTS, "rostest-%s-%s%s.log" % (pkg, name, suffix))
    start = time.time()
    rc, timed_out, out = run_group(["rostest", "--text", path], log_path, timeout_s, env)
    counts = parse_rostest_summary(out)
    tests = counts["tests"] or 0
    bad = (counts["errors"] or 0) + (counts["failures"] or 0)
    if timed_out or rc != 0 or counts["tests"] is None:
        bad = max(bad, 1)
    bad = min(bad, max(tests, 1))
    passed = max(tests - bad, 0)
    status = "TIMEOUT" if timed_out else ("ok" if bad == 0 else "FAILED")
    print("== rostest %-45s %-7s %d passed, %d failed  (%.0f s, log %s)" % (
        "%s/%s%s" % (pkg, os.path.basename(path), " (re-run)" if suffix else ""), status, passed,
        bad, time.time() - start, os.path.relpath(log_path, ROOT)), flush=True)
    names = []
    if bad:
        print("\n".join("   | " + line for line in out.strip().splitlines()[-40:]), flush=True)
        names.append("rostest %s/%s %s" % (pkg, os.path.basename(path), status))
    return passed, bad, names


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pytest-dir", action="append", help="pytest paths (default: tests/)")
    ap.add_argument("--rostest", action="append", help="rostest files (default: src/*/test/*.test)")
    ap.add_argument("-k", dest="pattern", help="only rostests whose path contains this; passed to pytest as -k too")
    ap.add_argument("--no-pytest", action="store_true")
    ap.add_argument("--no-rostest", action="store_true")
    ap.add_argument("--timeout", type=float, default=900, help="limit per rostest, seconds")
    ap.add_argument("--no-rerun", action="store_true",
                    help="do not re-run failed tests once (by default a test that fails and then "
                         "passes counts as passed and is listed as FLAKY)")
    args = ap.parse_args(argv)

    os.makedirs(ARTIFACTS, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("ROS_IP", "127.0.0.1")
    env["TEST_ARTIFACTS_DIR"] = os.path.dirname(ARTIFACTS)
    # A fresh ROS_HOME per run: logs and the rospack cache never touch ~/.ros, and runs
    # started side by side do not share log folders.
    ros_home = tempfile.mkdtemp(prefix="morbot_ros_home_")
    env["ROS_HOME"] = ros_home

    passed = failed = 0
    failures, flaky = [], []
    if not args.no_pytest:
        dirs = [os.path.abspath(d) for d in (args.pytest_dir or [os.path.join(ROOT, "tests")])]
        extra = ["-k", args.pattern] if args.pattern else []
        p, f, names, shaky = run_pytest(dirs, env, 3600, extra,
                                        os.path.join(ros_home, "pytest_cache"), not args.no_rerun)
        passed, failed = passed + p, failed + f
        failures += names
        flaky += shaky
    if not args.no_rostest:
        files = args.rostest or sorted(glob.glob(os.path.join(ROOT, "src", "*", "test", "*.test")))
        if args.pattern:
            files = [f for f in files if args.pattern in f]
        for path in files:
            p, f, names, shaky = run_rostest(os.path.abspath(path), env, args.timeout,
                                             not args.no_rerun)
            passed, failed = passed + p, failed + f
            failures += names
            flaky += shaky

    if passed + failed == 0:
        print("no test ran: that counts as a failure")
    shutil.rmtree(ros_home, ignore_errors=True)
    # The failures again at the end, so a log that keeps only its tail still names them.
    for name in flaky:
        print("FLAKY (failed, then passed when re-run; logs kept): " + name)
    for name in failures:
        print("FAILED: " + name)
    print("%d passed, %d failed" % (passed, failed))
    # For `make test`, which adds the PC and robot suites up into one closing line.
    with open(os.path.join(ARTIFACTS, "summary.txt"), "w") as f:
        f.write("%d %d\n" % (passed, failed))
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
