#!/usr/bin/env python3
"""The ship's MOOS community for topside_moos.test: a MOOSDB at localhost:PORT and
uFldNodeComms (no range limit, nothing stale), started by bare name (MOOS-IvP's bin/ on PATH),
stopped together when roslaunch stops this node.

Usage: moos_community.py PORT [roslaunch's name:=value arguments, ignored]
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

MISSION = """ServerHost = localhost
ServerPort = {port}
Community  = shoreside
MOOSTimeWarp = 1
LatOrigin  = 41.5
LongOrigin = -70.6

ProcessConfig = uFldNodeComms
{{
  AppTick   = 4
  CommsTick = 4
  COMMS_RANGE = nolimit
  STALE_TIME  = -1
  VERBOSE     = false
}}
"""


def main():
    args = [a for a in sys.argv[1:] if ":=" not in a]
    port = int(args[0])
    work = tempfile.mkdtemp(prefix="can_fleet_moos_")
    with open(os.path.join(work, "shoreside.moos"), "w") as f:
        f.write(MISSION.format(port=port))
    procs = []

    def stop(*_):
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
        sys.exit(0)

    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    try:
        procs.append(subprocess.Popen(["MOOSDB", "--moos_port=%d" % port], cwd=work))
        time.sleep(1.0)
        procs.append(subprocess.Popen(["uFldNodeComms", "shoreside.moos"], cwd=work))
    except OSError as e:
        sys.stderr.write("moos_community: %s (MOOS-IvP's bin/ on PATH?)\n" % e)
        for p in procs:
            p.terminate()
        sys.exit(1)
    while all(p.poll() is None for p in procs):
        time.sleep(0.2)
    # One of them died: say which, and stop the other.
    for p in procs:
        if p.poll() is not None:
            sys.stderr.write("moos_community: %s exited with %d\n" % (p.args[0], p.returncode))
    stop()


if __name__ == "__main__":
    main()
