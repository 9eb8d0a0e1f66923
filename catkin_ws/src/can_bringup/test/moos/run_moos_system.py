#!/usr/bin/env python3
"""Set up and run the real-MOOSDB system test (moos_system.test).

1. Build core-moos's MOOSDB from ../shared/third_party/core-moos-*.tar.gz (the repository
   root's sibling) once into the build tree. Without ../shared the test is skipped with a
   message, except under CI=true, where that is a failure.
2. Make a virtualenv under the build tree with pymoos2 from PyPI, the independent MOOS client.
3. Pick a free TCP port and run rostest with it.

Writes a JUnit file of the set-up steps (--junit) so catkin_test_results counts them; the
rostest writes its own result file next to it. The steps are moos_test_setup's, shared with
../moos_ivp/run_moos_ivp_test.py.

usage: run_moos_system.py --repo-root DIR --build-dir DIR --results-dir DIR --junit FILE
"""
import argparse
import glob
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import moos_test_setup as setup  # noqa: E402

SUITE = "moos_system_setup"


def build_moosdb(shared, build_dir):
    """Returns (path to MOOSDB, error or None); (None, None) when there is no tarball."""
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
    with setup.build_lock(os.path.join(build_dir, "core_moos.lock")):
        if os.access(exe, os.X_OK):
            return exe, None
        err = setup.run_logged([["tar", "xzf", tar, "-C", build_dir],
                                ["cmake", "-S", src, "-B", os.path.join(src, "build"),
                                 "-DCMAKE_BUILD_TYPE=Release"],
                                ["make", "-C", os.path.join(src, "build"), "-j2", "MOOSDB"]],
                               log)
    if err:
        return None, "building MOOSDB failed: " + err
    if not os.access(exe, os.X_OK):
        return None, "MOOSDB not found at %s after the build (log: %s)" % (exe, log)
    return exe, None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo-root", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--results-dir", required=True)
    ap.add_argument("--junit", required=True)
    a = ap.parse_args()
    a.build_dir = os.path.abspath(a.build_dir)
    a.results_dir = os.path.abspath(a.results_dir)
    shared = os.path.join(os.path.abspath(a.repo_root), "..", "shared")
    cases = []
    t0 = time.time()
    exe, err = build_moosdb(shared, a.build_dir)
    if exe is None and err is None:
        msg = ("no %s/third_party/core-moos-*.tar.gz: cannot build the MOOSDB, so the real-MOOSDB "
               "system test is skipped" % os.path.normpath(shared))
        print("[moos_system] " + msg)
        setup.write_junit(a.junit, SUITE,
                          [setup.missing_shared_case("build_moosdb", msg, time.time() - t0)])
        return 0
    cases.append(("build_moosdb", err, time.time() - t0, None))
    if err:
        setup.write_junit(a.junit, SUITE, cases)
        print("[moos_system] " + err)
        return 0
    t1 = time.time()
    py, err = setup.ensure_venv(os.path.join(a.build_dir, "pymoos2_venv"))
    cases.append(("install_pymoos2", err, time.time() - t1, None))
    if err:
        setup.write_junit(a.junit, SUITE, cases)
        print("[moos_system] " + err)
        return 0
    port = setup.free_port()
    t2 = time.time()
    results = "test_moos_system.xml"
    cmd = setup.rostest_command("can_bringup", "moos_system.test", a.results_dir, results,
                                ["moos_port:=%d" % port, "moosdb:=%s" % exe,
                                 "venv_python:=%s" % py])
    print("[moos_system] " + " ".join(cmd))
    r = subprocess.run(cmd)
    cases.append(setup.rostest_case("rostest_ran", r.returncode, results, time.time() - t2))
    setup.write_junit(a.junit, SUITE, cases)
    return 0


if __name__ == "__main__":
    sys.exit(main())
