#!/usr/bin/env python3
"""Set up MOOS-IvP and run a rostest that needs its apps (moos_helm.test, and any other test
that takes moos_port and finds MOOSDB, pHelmIvP, uFldNodeComms, ... on PATH).

1. Build MOOS-IvP's robot apps from ../shared/third_party/moos-ivp-*.tar.xz (the repository
   root's sibling) ONCE into --build-dir (`./build.sh --minrobot --with-proj=off -j2`, about
   10 minutes on 2 cores). A later run reuses it while the tree is named after the newest
   tarball, its stamp names that tarball and the apps are there. Without ../shared the test is
   skipped with a message; under CI=true that is a failure. --moos-ivp-bin DIR uses an existing
   build's bin/ instead (for development; CI builds its own).
2. With --pymoos2, a virtualenv with pymoos2 (the independent MOOS client) in --venv, passed to
   the rostest as venv_python:=PYTHON.
3. Puts the apps' bin/ first on PATH (MOOS-IvP apps must be started by their bare names: by a
   full path they take the path as their name and find no ProcessConfig block), picks a free
   TCP port and runs `rostest PKG FILE moos_port:=PORT [args...]`.

Writes a JUnit file of the set-up steps (--junit) so catkin_test_results counts them; the
rostest writes rostest-<FILE's stem>.xml into --results-dir/PKG.

usage: run_moos_ivp_test.py --repo-root DIR --build-dir DIR --results-dir DIR --junit FILE
           [--moos-ivp-bin DIR] [--pymoos2 [--venv DIR]] --rostest PKG FILE [args...]
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "moos"))
import moos_test_setup as setup  # noqa: E402

# The apps this package's tests and can_fleet's start; a tree without one of them is rebuilt.
APPS = ("MOOSDB", "pHelmIvP", "pNodeReporter", "uFldNodeComms", "uPokeDB")
STAMP = ".can_dyn_built_from"


def missing_apps(bin_dir):
    return [a for a in APPS if not os.access(os.path.join(bin_dir, a), os.X_OK)]


def build_moos_ivp(shared, build_dir):
    """Returns (bin/ of the build, error or None); (None, None) when there is no tarball."""
    tars = sorted(glob.glob(os.path.join(shared, "third_party", "moos-ivp-*.tar.xz")))
    if not tars:
        return None, None
    tar = os.path.basename(tars[-1])
    src = os.path.join(build_dir, tar[: -len(".tar.xz")])
    bin_dir = os.path.join(src, "bin")
    stamp = os.path.join(src, STAMP)

    def cached():
        try:
            with open(stamp) as f:
                return f.read().strip() == tar and not missing_apps(bin_dir)
        except OSError:
            return False

    if cached():
        return bin_dir, None
    log = os.path.join(build_dir, "moos_ivp_build.log")
    with setup.build_lock(os.path.join(build_dir, "moos_ivp.lock")):
        if cached():
            return bin_dir, None
        # A half-built or foreign tree is not worth patching up: start from the tarball.
        shutil.rmtree(src, ignore_errors=True)
        if os.path.exists(log):
            os.remove(log)
        print("[moos_ivp] building MOOS-IvP from %s (about 10 minutes; log: %s)" % (tar, log))
        sys.stdout.flush()
        err = setup.run_logged([["tar", "xJf", tars[-1], "-C", build_dir]], log)
        err = err or setup.run_logged([["./build.sh", "--minrobot", "--with-proj=off", "-j2"]],
                                      log, cwd=src)
        if err:
            return None, "building MOOS-IvP failed: " + err
        missing = missing_apps(bin_dir)
        if missing:
            return None, "after the MOOS-IvP build, %s missing from %s (log: %s)" % (
                ", ".join(missing), bin_dir, log)
        with open(stamp, "w") as f:
            f.write(tar + "\n")
    return bin_dir, None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repo-root", required=True)
    ap.add_argument("--build-dir", required=True, help="where MOOS-IvP is built and cached")
    ap.add_argument("--results-dir", required=True)
    ap.add_argument("--junit", required=True, help="JUnit file of the set-up steps")
    ap.add_argument("--moos-ivp-bin", help="use this existing MOOS-IvP bin/ (no build)")
    ap.add_argument("--pymoos2", action="store_true", help="pass venv_python:= with pymoos2")
    ap.add_argument("--venv", help="the pymoos2 virtualenv (default BUILD_DIR/pymoos2_venv)")
    ap.add_argument("--rostest", nargs=argparse.REMAINDER, required=True,
                    metavar="PKG FILE [ARG:=VALUE ...]")
    a = ap.parse_args()
    if len(a.rostest) < 2:
        ap.error("--rostest needs PKG FILE")
    pkg, test_file, extra = a.rostest[0], a.rostest[1], a.rostest[2:]
    stem = os.path.splitext(os.path.basename(test_file))[0]
    suite = stem + "_setup"
    tag = "[%s] " % stem
    build_dir = os.path.abspath(a.build_dir)
    results_dir = os.path.abspath(a.results_dir)
    shared = os.path.join(os.path.abspath(a.repo_root), "..", "shared")
    cases = []
    t0 = time.time()
    if a.moos_ivp_bin:
        bin_dir = os.path.abspath(a.moos_ivp_bin)
        missing = missing_apps(bin_dir)
        err = ("--moos-ivp-bin %s lacks %s" % (bin_dir, ", ".join(missing))) if missing else None
        cases.append(("moos_ivp_bin", err, time.time() - t0, None))
    else:
        bin_dir, err = build_moos_ivp(shared, build_dir)
        if bin_dir is None and err is None:
            msg = ("no %s/third_party/moos-ivp-*.tar.xz: cannot build MOOS-IvP, so %s is "
                   "skipped" % (os.path.normpath(shared), test_file))
            print(tag + msg)
            setup.write_junit(a.junit, suite,
                              [setup.missing_shared_case("build_moos_ivp", msg, time.time() - t0)])
            return 0
        cases.append(("build_moos_ivp", err, time.time() - t0, None))
        print(tag + "MOOS-IvP apps ready in %.0f s: %s" % (time.time() - t0, bin_dir))
    if err:
        print(tag + err)
        setup.write_junit(a.junit, suite, cases)
        return 0
    args = list(extra)
    if a.pymoos2:
        t1 = time.time()
        py, err = setup.ensure_venv(os.path.abspath(a.venv or
                                                    os.path.join(build_dir, "pymoos2_venv")))
        cases.append(("install_pymoos2", err, time.time() - t1, None))
        if err:
            print(tag + err)
            setup.write_junit(a.junit, suite, cases)
            return 0
        args.append("venv_python:=%s" % py)
    env = dict(os.environ)
    env["PATH"] = bin_dir + os.pathsep + env.get("PATH", "")
    port = setup.free_port()
    results = stem + ".xml"
    cmd = setup.rostest_command(pkg, test_file, results_dir, results,
                                ["moos_port:=%d" % port] + args)
    print(tag + "PATH=%s:... %s" % (bin_dir, " ".join(cmd)))
    sys.stdout.flush()
    t2 = time.time()
    r = subprocess.run(cmd, env=env)
    cases.append(setup.rostest_case("rostest_ran", r.returncode, results, time.time() - t2))
    print(tag + "rostest took %.0f s" % (time.time() - t2))
    setup.write_junit(a.junit, suite, cases)
    return 0


if __name__ == "__main__":
    sys.exit(main())
