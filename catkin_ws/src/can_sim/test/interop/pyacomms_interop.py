#!/usr/bin/env python3
"""Interop test: every sentence the simulator emits must parse with WHOI's pyacomms (PyPI acomms
3.1.1, installed into a virtualenv under the build tree) to the same field values our decoder
reports. Writes a JUnit file so catkin_test_results counts it.

usage: pyacomms_interop.py --venv DIR --sim-emit EXE --decode-log EXE --junit FILE
"""
import argparse
import json
import os
import subprocess
import sys
import time
import xml.sax.saxutils as su

PIN = "acomms==3.1.1"


def write_junit(path, cases):
    """cases: list of (name, failure_message or None, seconds)."""
    failures = sum(1 for c in cases if c[1])
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write('<testsuite name="pyacomms_interop" tests="%d" failures="%d" errors="0" time="%.3f">\n'
                % (len(cases), failures, sum(c[2] for c in cases)))
        for name, fail, secs in cases:
            f.write('  <testcase classname="pyacomms_interop" name="%s" time="%.3f"' % (name, secs))
            if fail:
                f.write('>\n    <failure message=%s>%s</failure>\n  </testcase>\n'
                        % (su.quoteattr(fail[:300]), su.escape(fail)))
            else:
                f.write('/>\n')
        f.write('</testsuite>\n')


def ensure_venv(venv):
    py = os.path.join(venv, "bin", "python")
    probe = [py, "-c", "import acomms, importlib.metadata as m; "
             "assert m.version('acomms') == '3.1.1'"]
    if os.path.exists(py) and subprocess.run(probe, capture_output=True).returncode == 0:
        return py, None
    r = subprocess.run([sys.executable, "-m", "venv", venv], capture_output=True, text=True)
    if r.returncode != 0:
        return None, "python3 -m venv failed (is python3-venv installed?): " + r.stderr[-800:]
    r = subprocess.run([py, "-m", "pip", "install", "--disable-pip-version-check", "-q",
                        "--timeout", "30", PIN], capture_output=True, text=True)
    if r.returncode != 0:
        return None, ("pip could not install %s from PyPI (network or index problem), so the "
                      "interop test cannot run: %s" % (PIN, (r.stderr or r.stdout)[-800:]))
    return py, None


# Runs inside the venv: parse each raw line with pyacomms and print one JSON object per line.
CHILD = r'''
import calendar, json, sys, datetime
from acomms.micromodem import Message
from acomms.messageparser import MessageParser
from acomms.cyclestats import CycleStats, TransmitStats

class Rec:
    def __init__(self, calls): self.__dict__["_calls"] = calls
    def __getattr__(self, n):
        def f(*a, **k): self._calls.append((n, a))
        return f

class Log:
    def __init__(self, errs): self.errs = errs
    def warn(self, m): self.errs.append(str(m))
    warning = warn
    def error(self, m): self.errs.append(str(m))
    def info(self, m): pass
    def debug(self, m): pass

def ep(dt):
    return calendar.timegm(dt.utctimetuple()) + dt.microsecond * 1e-6

def jsonable(o):
    if isinstance(o, datetime.datetime): return ep(o)
    if isinstance(o, (bytes, bytearray)): return o.hex().upper()
    return o

for raw in sys.stdin:
    raw = raw.rstrip("\n")
    out = {"raw": raw}
    try:
        msg = Message(raw)
        out["type"] = msg["type"]
        out["params"] = msg["params"]
        calls, errs = [], []
        modem = Rec(calls)
        modem.__dict__["state"] = Rec(calls)
        modem.__dict__["_daemon_log"] = Log(errs)
        modem.__dict__["config_data"] = {}
        modem.__dict__["set_host_clock_flag"] = False
        t = msg["type"]
        if t == "CACST":
            c = CycleStats.from_nmea_msg(msg)
            out["fields"] = {k: jsonable(v) for k, v in c.items()}
        elif t == "CAXST":
            x = TransmitStats.from_nmea_msg(msg)
            out["fields"] = {k: jsonable(v) for k, v in x.items()}
        else:
            MessageParser(modem).parse(msg)
            ev = {}
            for name, args in calls:
                vals = []
                for a in args:
                    if hasattr(a, "__dict__") and not isinstance(a, dict):
                        vals.append({k: jsonable(v) for k, v in vars(a).items()})
                    else:
                        vals.append(jsonable(a))
                ev[name] = vals
            out["events"] = ev
            out["config_data"] = modem.config_data
        out["errors"] = errs
    except Exception as e:
        out["exception"] = "%s: %s" % (type(e).__name__, e)
    print(json.dumps(out))
'''


def close(a, b, tol=1e-6):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, bool) or isinstance(b, bool):
        return int(a) == int(b)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return abs(a - b) <= tol
    return a == b


def compare(ours, theirs):
    """Return a list of mismatch strings for one sentence."""
    bad = []
    if "exception" in theirs:
        return ["pyacomms raised " + theirs["exception"]]
    if theirs.get("errors"):
        return ["pyacomms logged errors: %s" % theirs["errors"]]
    if not ours.get("ok"):
        return ["our decoder rejected it: %s" % ours.get("error")]
    t = theirs["type"]
    if ours["sentence"] != t:
        return ["sentence id %s vs %s" % (ours["sentence"], t)]
    if t in ("CACST", "CAXST"):
        f = theirs["fields"]
        for k, v in f.items():
            if t == "CACST" and ours["version_number"] < 6 and k in ("toa", "toa_mode"):
                continue  # pyacomms gives v0/3/4 no toa_mode and dates the toa from the host
            if k not in ours:
                bad.append("%s: field %s missing in ours" % (t, k))
            elif not close(ours[k], v):
                bad.append("%s.%s: ours %r, pyacomms %r" % (t, k, ours[k], v))
        return bad
    ev = theirs.get("events", {})
    def need(name):
        if name not in ev:
            bad.append("%s: pyacomms did not call %s (got %s)" % (t, name, list(ev)))
            return None
        return ev[name]
    def cmp_obj(obj, keys):
        for k in keys:
            if not close(ours.get(k), obj.get(k)):
                bad.append("%s.%s: ours %r, pyacomms %r" % (t, k, ours.get(k), obj.get(k)))
    if t == "CACYC":
        a = need("got_cacyc")
        if a: cmp_obj(a[0], ["src", "dest", "rate_num", "ack", "num_frames"])
    elif t == "CADRQ":
        a = need("got_cadrq")
        if a: cmp_obj(a[0], ["src", "dest", "ack", "num_bytes", "frame_num"])
    elif t == "CARXD":
        a = need("got_carx")
        if a:
            o = dict(a[0])
            o["data"] = o["data"] or ""
            cmp_obj(o, ["src", "dest", "ack", "frame_num", "data"])
    elif t == "CAMPA":
        a = need("got_campa")
        if a and (a[0], a[1]) != (ours["src"], ours["dest"]):
            bad.append("CAMPA: ours %r pyacomms %r" % ((ours["src"], ours["dest"]), a))
    elif t == "CAMPR":
        a = need("on_campr")
        if a: cmp_obj(a[0], ["src", "dest", "owtt"])
    elif t == "CACFG":
        cd = theirs.get("config_data", {})
        if cd.get(ours["key"]) != ours["value"]:
            bad.append("CACFG: ours %s=%s, pyacomms %r" % (ours["key"], ours["value"], cd))
    elif t == "CAREV":
        need("got_carev")
        p = theirs["params"]
        if (p[1], p[2]) != (ours["ident"], ours["version"]):
            bad.append("CAREV: ours %r pyacomms params %r" % ((ours["ident"], ours["version"]), p))
    elif t == "SNTTA":
        a = need("got_sntta")
        if a:
            tt = [x if x is not None else 0.0 for x in ours["travel_times"]]
            if not all(close(x, y) for x, y in zip(tt, a[0]["travel_times"])):
                bad.append("SNTTA travel times: ours %r pyacomms %r" % (tt, a[0]["travel_times"]))
    elif t in ("CATMS", "CATMQ", "CACLK", "CATXD", "CAMPC", "CAERR", "CAMSG"):
        # pyacomms only logs or ignores these; compare its field split with our typed fields.
        p = theirs["params"]
        if t == "CATXD":
            got = (int(p[0]), int(p[1]), bool(int(p[2])), p[3].upper())
            want = (ours["src"], ours["dest"], ours["ack"], ours["data"])
            if got != want:
                bad.append("CATXD: ours %r pyacomms %r" % (want, got))
        elif t == "CAMPC":
            if (int(p[0]), int(p[1])) != (ours["src"], ours["dest"]):
                bad.append("CAMPC mismatch")
        elif t == "CACLK":
            import calendar as c
            want = c.timegm(tuple(int(x) for x in p) + (0, 0, 0))
            if not close(want, ours["time"]):
                bad.append("CACLK: ours %r, pyacomms fields give %r" % (ours["time"], want))
    else:
        bad.append("sentence %s emitted by the simulator is not covered by this test" % t)
    return bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--venv", required=True)
    ap.add_argument("--sim-emit", required=True)
    ap.add_argument("--decode-log", required=True)
    ap.add_argument("--junit", required=True)
    a = ap.parse_args()
    t0 = time.time()
    py, err = ensure_venv(a.venv)
    if err:
        write_junit(a.junit, [("install_pyacomms", err, time.time() - t0)])
        print(err)
        return 0  # the JUnit failure is the result; catkin_test_results reports it
    cases = [("install_pyacomms", None, time.time() - t0)]
    for version in (6, 8, 0):
        t1 = time.time()
        emitted = subprocess.run([a.sim_emit, "--cycles", "2", "--cst-version", str(version)],
                                 capture_output=True, text=True, check=True).stdout.splitlines()
        raw = [l.split(" ", 1)[1] for l in emitted]
        ours = [json.loads(l) for l in subprocess.run(
            [a.decode_log, "-"], input="\n".join(emitted) + "\n", capture_output=True, text=True,
            check=True).stdout.splitlines()]
        theirs = [json.loads(l) for l in subprocess.run(
            [py, "-c", CHILD], input="\n".join(raw) + "\n", capture_output=True, text=True,
            check=True).stdout.splitlines()]
        problems = []
        seen = set()
        if len(ours) != len(raw) or len(theirs) != len(raw):
            problems.append("line count mismatch %d/%d/%d" % (len(raw), len(ours), len(theirs)))
        for o, th in zip(ours, theirs):
            seen.add(th.get("type"))
            for p in compare(o, th):
                problems.append("%s\n    line: %s" % (p, th["raw"]))
        for must in ("CACST", "CAXST", "CARXD", "CACYC", "CADRQ", "CAREV", "CACFG"):
            if must not in seen:
                problems.append("simulator emitted no %s" % must)
        msg = None
        if problems:
            msg = "%d mismatches, e.g.:\n%s" % (len(problems), "\n".join(problems[:15]))
        name = "cst_v%d_%d_sentences_%s" % (version, len(raw), "_".join(sorted(t for t in seen if t)))
        cases.append((name[:200], msg, time.time() - t1))
        print("%s: %s" % (name, "ok" if not msg else msg))
    write_junit(a.junit, cases)
    return 0


if __name__ == "__main__":
    sys.exit(main())
