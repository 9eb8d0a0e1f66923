#!/usr/bin/env python3
"""Set up and run the real-MOOSDB system test (moos_system.test).

1. Build core-moos's MOOSDB from ../shared/third_party/core-moos-*.tar.gz (the repository
   root's sibling) once into the build tree. Without ../shared the test is skipped with a
   message, except under CI=true, where that is a failure.
2. Make a virtualenv under the build tree with pymoos2 from PyPI, the independent MOOS client.
3. Pick a free TCP port and run rostest with it.

Writes a JUnit file of the set-up steps (--junit) so catkin_test_results counts them; the
rostest writes its own result file next to it.

usage: run_moos_system.py --repo-root DIR --build-dir DIR --results-dir DIR --junit FILE
"""
import argparse
import glob
import os
import socket
import subprocess
import sys
import time
import xml.sax.saxutils as su

PIN = "pymoos2==0.1.0"


def write_junit(path, cases):
    """cases: (name, failure or None, seconds, skipped message or None)."""
    failures = sum(1 for c in cases if c[1])
    skipped = sum(1 for c in cases if c[3])
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<testsuite name="moos_system_setup" tests="%d" failures="%d" errors="0" '
                'skipped="%d" time="%.3f">\n'
                % (len(cases), failures, skipped, sum(c[2] for c in cases)))
        for name, fail, secs, skip in cases:
            f.write('  <testcase classname="moos_system_setup" name="%s" time="%.3f"' % (name, secs))
            if fail:
                f.write('>\n    <failure message=%s>%s</failure>\n  </testcase>\n'
                        % (su.quoteattr(fail[:300]), su.escape(fail)))
            elif skip:
                f.write('>\n    <skipped message=%s/>\n  </testcase>\n' % su.quoteattr(skip))
            else:
                f.write('/>\n')
        f.write('</testsuite>\n')


def build_moosdb(shared, build_dir):
    """Returns (path to MOOSDB, error or None)."""
    tars = sorted(glob.glob(os.path.join(shared, "third_party", "core-moos-*.tar.gz")))
    if not tars:
        return None, None
    tar = tars[-1]
    name = os.path.basename(tar)[: -len(".tar.gz")]
    src = os.path.join(build_dir, name)
    exe = os.path.join(src, "build", "bin", "MOOSDB")
    if os.access(exe, os.X_OK):
        return exe, None
    log = os.path.join(build_dir, "core_moos_build.log")
    os.makedirs(build_dir, exist_ok=True)
    with open(log, "w") as lf:
        steps = [["tar", "xzf", tar, "-C", build_dir],
                 ["cmake", "-S", src, "-B", os.path.join(src, "build"),
                  "-DCMAKE_BUILD_TYPE=Release"],
                 ["make", "-C", os.path.join(src, "build"), "-j2", "MOOSDB"]]
        for cmd in steps:
            lf.write("$ %s\n" % " ".join(cmd))
            lf.flush()
            if subprocess.run(cmd, stdout=lf, stderr=subprocess.STDOUT).returncode != 0:
                return None, "building MOOSDB failed at `%s` (log: %s)" % (" ".join(cmd), log)
    if not os.access(exe, os.X_OK):
        return None, "MOOSDB not found at %s after the build (log: %s)" % (exe, log)
    return exe, None


def ensure_venv(venv):
    py = os.path.join(venv, "bin", "python")
    probe = [py, "-c", "import pymoos2, importlib.metadata as m; "
             "assert m.version('pymoos2') == '%s'" % PIN.split("==")[1]]
    if os.path.exists(py) and subprocess.run(probe, capture_output=True).returncode == 0:
        return py, None
    r = subprocess.run(["/usr/bin/python3", "-m", "venv", venv], capture_output=True, text=True)
    if r.returncode != 0:
        return None, "python3 -m venv failed (is python3-venv installed?): " + r.stderr[-800:]
    r = subprocess.run([py, "-m", "pip", "install", "--disable-pip-version-check", "-q",
                        "--timeout", "30", PIN], capture_output=True, text=True)
    if r.returncode != 0:
        return None, ("pip could not install %s from PyPI (network or index problem): %s"
                      % (PIN, (r.stderr or r.stdout)[-800:]))
    return py, None


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo-root", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--results-dir", required=True)
    ap.add_argument("--junit", required=True)
    a = ap.parse_args()
    a.build_dir = os.path.abspath(a.build_dir)
    a.results_dir = os.path.abspath(a.results_dir)
    ci = os.environ.get("CI", "").lower() == "true"
    shared = os.path.join(os.path.abspath(a.repo_root), "..", "shared")
    cases = []
    t0 = time.time()
    exe, err = build_moosdb(shared, a.build_dir)
    if exe is None and err is None:
        msg = ("no %s/third_party/core-moos-*.tar.gz: cannot build the MOOSDB, so the real-MOOSDB "
               "system test is skipped" % os.path.normpath(shared))
        print("[moos_system] " + msg)
        if ci:
            write_junit(a.junit, [("build_moosdb", "CI=true: " + msg, time.time() - t0, None)])
        else:
            write_junit(a.junit, [("build_moosdb", None, time.time() - t0, msg)])
        return 0
    cases.append(("build_moosdb", err, time.time() - t0, None))
    if err:
        write_junit(a.junit, cases)
        print("[moos_system] " + err)
        return 0
    t1 = time.time()
    py, err = ensure_venv(os.path.join(a.build_dir, "pymoos2_venv"))
    cases.append(("install_pymoos2", err, time.time() - t1, None))
    if err:
        write_junit(a.junit, cases)
        print("[moos_system] " + err)
        return 0
    port = free_port()
    t2 = time.time()
    cmd = [sys.executable, "/usr/bin/rostest", "--package=can_bringup",
           "--results-filename", "test_moos_system.xml",
           "--results-base-dir", a.results_dir, "can_bringup", "moos_system.test",
           "moos_port:=%d" % port, "moosdb:=%s" % exe, "venv_python:=%s" % py]
    print("[moos_system] " + " ".join(cmd))
    r = subprocess.run(cmd)
    cases.append(("rostest_ran", None if r.returncode == 0 else
                  "rostest exited %d (see rostest-test_moos_system.xml)" % r.returncode,
                  time.time() - t2, None))
    write_junit(a.junit, cases)
    return 0


if __name__ == "__main__":
    sys.exit(main())
