"""Set-up steps shared by the runners of the real-MOOS tests (run_moos_system.py,
../moos_ivp/run_moos_ivp_test.py): the JUnit file of the set-up steps, the missing-../shared
rule, logged build steps, a free TCP port, the pymoos2 virtualenv and the rostest command.

Each step is a case (name, failure or None, seconds, skipped message or None); the runner writes
them with write_junit so catkin_test_results counts them next to the rostest's own file.
"""
import contextlib
import fcntl
import os
import socket
import subprocess
import sys
import xml.sax.saxutils as su

PYMOOS2_PIN = "pymoos2==0.1.0"


def is_ci():
    return os.environ.get("CI", "").lower() == "true"


def write_junit(path, suite, cases):
    """cases: (name, failure or None, seconds, skipped message or None)."""
    failures = sum(1 for c in cases if c[1])
    skipped = sum(1 for c in cases if c[3])
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<testsuite name=%s tests="%d" failures="%d" errors="0" skipped="%d" '
                'time="%.3f">\n' % (su.quoteattr(suite), len(cases), failures, skipped,
                                     sum(c[2] for c in cases)))
        for name, fail, secs, skip in cases:
            f.write('  <testcase classname=%s name=%s time="%.3f"'
                    % (su.quoteattr(suite), su.quoteattr(name), secs))
            if fail:
                f.write('>\n    <failure message=%s>%s</failure>\n  </testcase>\n'
                        % (su.quoteattr(fail[:300]), su.escape(fail)))
            elif skip:
                f.write('>\n    <skipped message=%s/>\n  </testcase>\n' % su.quoteattr(skip))
            else:
                f.write('/>\n')
        f.write('</testsuite>\n')


def missing_shared_case(name, msg, secs):
    """The case for a third-party tarball that is not there: a skip on a developer's machine
    (../shared is not part of a clone), a failure under CI=true (CI always has it, so a miss
    there is a broken set-up, not a choice)."""
    if is_ci():
        return (name, "CI=true: " + msg, secs, None)
    return (name, None, secs, msg)


def run_logged(steps, log_path, cwd=None):
    """Runs each command of steps in turn, appending its output to log_path. Returns None, or
    the failure message naming the command and the log."""
    os.makedirs(os.path.dirname(os.path.abspath(log_path)), exist_ok=True)
    with open(log_path, "a") as lf:
        for cmd in steps:
            lf.write("$ %s\n" % " ".join(cmd))
            lf.flush()
            if subprocess.run(cmd, stdout=lf, stderr=subprocess.STDOUT, cwd=cwd).returncode:
                return "`%s` failed (log: %s)" % (" ".join(cmd), log_path)
    return None


@contextlib.contextmanager
def build_lock(path):
    """Two test runs sharing a build tree must not build the same third-party tree at once."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def ensure_venv(venv):
    """A virtualenv with pymoos2 (the independent MOOS client), reused while its pin matches.
    Returns (its python, error or None)."""
    py = os.path.join(venv, "bin", "python")
    probe = [py, "-c", "import pymoos2, importlib.metadata as m; "
             "assert m.version('pymoos2') == '%s'" % PYMOOS2_PIN.split("==")[1]]
    with build_lock(venv + ".lock"):
        if os.path.exists(py) and subprocess.run(probe, capture_output=True).returncode == 0:
            return py, None
        r = subprocess.run(["/usr/bin/python3", "-m", "venv", venv], capture_output=True,
                           text=True)
        if r.returncode != 0:
            return None, "python3 -m venv failed (is python3-venv installed?): " + r.stderr[-800:]
        r = subprocess.run([py, "-m", "pip", "install", "--disable-pip-version-check", "-q",
                            "--timeout", "30", PYMOOS2_PIN], capture_output=True, text=True)
    if r.returncode != 0:
        return None, ("pip could not install %s from PyPI (network or index problem): %s"
                      % (PYMOOS2_PIN, (r.stderr or r.stdout)[-800:]))
    return py, None


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def rostest_command(pkg, test_file, results_dir, results_name, args):
    """rostest of pkg's test_file writing results_dir/pkg/rostest-<results_name>."""
    return [sys.executable, "/usr/bin/rostest", "--package=%s" % pkg,
            "--results-filename", results_name, "--results-base-dir", results_dir,
            pkg, test_file] + list(args)


def rostest_case(name, returncode, results_name, secs):
    return (name, None if returncode == 0 else
            "rostest exited %d (see rostest-%s)" % (returncode, results_name), secs, None)
