"""An independent MOOS client for the real-MOOS tests: pymoos2 in a child process under the
test virtualenv (rospy's python has no pymoos2), speaking JSON lines both ways. Shared by
test_moos_system.py and ../moos_ivp/test_moos_helm.py."""
import json
import subprocess
import threading
import time

# Runs in the venv. argv: port, client name, variables to register. JSON lines out (mail:
# key, MOOS time t, local receipt rx, source, v or s), JSON lines in (postings: key, value).
CHILD = r'''
import json, sys, threading, time
from pymoos2 import MOOSCommClient
c = MOOSCommClient("127.0.0.1", int(sys.argv[1]), sys.argv[2], comm_tick=20.0)
for v in sys.argv[3:]:
    c.register(v, 0.0)
c.start()
def reader():
    for line in sys.stdin:
        d = json.loads(line)
        c.notify(d["key"], d["value"])
threading.Thread(target=reader, daemon=True).start()
while True:
    for m in c.fetch():
        out = {"key": m.key, "t": m.time, "rx": time.time(), "src": m.src}
        if m.is_double():
            out["v"] = m.double()
        else:
            out["s"] = m.string()
        sys.stdout.write(json.dumps(out) + "\n")
    sys.stdout.flush()
    time.sleep(0.02)
'''


class MoosChild:
    """mail: every message received, in order (dicts as CHILD writes them), guarded by lock."""

    def __init__(self, python, port, name, variables, lock=None):
        self.lock = lock or threading.Lock()
        self.mail = []
        self.proc = subprocess.Popen([python, "-c", CHILD, str(port), name] + list(variables),
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                     bufsize=1)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            try:
                d = json.loads(line)
            except ValueError:
                continue
            with self.lock:
                self.mail.append(d)

    def post(self, key, value):
        self.proc.stdin.write(json.dumps({"key": key, "value": value}) + "\n")
        self.proc.stdin.flush()

    def latest(self, key):
        with self.lock:
            for d in reversed(self.mail):
                if d["key"] == key:
                    return d
        return None

    def received(self, key, since=0.0):
        """Messages of key received (local time) at or after since."""
        with self.lock:
            return [d for d in self.mail if d["key"] == key and d["rx"] >= since]

    def close(self):
        self.proc.kill()
        self.proc.wait()


def wait_until(pred, timeout_s, is_shutdown=lambda: False, period_s=0.05):
    """Polls pred until it holds or timeout_s passes (wall clock); returns its last value."""
    end = time.time() + timeout_s
    while time.time() < end and not is_shutdown():
        if pred():
            return True
        time.sleep(period_s)
    return pred()
