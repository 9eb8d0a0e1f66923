#!/usr/bin/env python3
"""Real-MOOSDB system test of the MOOS bridge in sim.launch (moos_system.test).

An independent MOOS client (pymoos2, in a child process under the test virtualenv) reads NAV_*
and, like pHelmIvP, posts IVPHELM_STATE=DRIVE and DESIRED_HEADING/SPEED/DEPTH at 2 Hz. Checks:
  1. NAV_X/NAV_Y against the simulator's truth (and against can_nav's own odometry, which
     isolates the bridge's grid and timing from the filter's error);
  2. DESIRED_HEADING = heading + 90 deg for turn_phase_s turns the vehicle to within
     max_heading_error_deg and holds DESIRED_DEPTH;
  3. MOOSDB killed: helm/release within helm_timeout_s and no helm command after it; MOOSDB
     restarted: the bridge reconnects.
"""
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from can_msgs.msg import HelmCommand
from diagnostic_msgs.msg import DiagnosticArray
from iver3_interface.msg import FrontseatStatus
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from moos_child import MoosChild, wait_until  # noqa: E402


def heading_from_quat(q):
    yaw_enu = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
    return math.degrees(math.pi / 2 - yaw_enu) % 360.0


def ang_diff(a, b):
    return (a - b + 180.0) % 360.0 - 180.0


class MoosSystem(unittest.TestCase):
    def setUp(self):
        self.port = int(rospy.get_param("~moos_port"))
        self.moosdb = rospy.get_param("~moosdb")
        self.py = rospy.get_param("~venv_python")
        self.lock = threading.Lock()
        self.truth = []   # (wall s, x, y, depth, heading deg)
        self.odom = []    # (wall s, x, y)
        self.mail = []    # dicts from the child
        self.helm = []    # (wall s, HelmCommand)
        self.release = []  # wall s
        self.diag = {}
        self.fs = []  # (wall s, backseat_commanding, mode)
        self.db = None
        self.dbdir = tempfile.mkdtemp(prefix="moosdb_")
        rospy.Subscriber("/sim/vehicle/truth", Odometry, self.on_truth)
        rospy.Subscriber("/can_nav/odom", Odometry, self.on_odom)
        rospy.Subscriber("/helm/command", HelmCommand, self.on_helm)
        rospy.Subscriber("/helm/release", Empty, self.on_release)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag)
        rospy.Subscriber("/frontseat/status", FrontseatStatus, self.on_fs)
        self.start_db()
        self.moos = MoosChild(self.py, self.port, "moos_system_test",
                              ["NAV_X", "NAV_Y", "NAV_LAT", "NAV_LONG", "NAV_DEPTH",
                               "NAV_HEADING", "NAV_YAW", "NAV_SPEED", "CAN_NAV_STATUS"],
                              lock=self.lock)
        self.mail = self.moos.mail

    def tearDown(self):
        self.moos.close()
        self.stop_db()

    def start_db(self):
        self.db = subprocess.Popen([self.moosdb, "--moos_port=%d" % self.port],
                                   cwd=self.dbdir, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)

    def stop_db(self):
        if self.db and self.db.poll() is None:
            self.db.send_signal(signal.SIGKILL)
            self.db.wait()

    def on_truth(self, m):
        p = m.pose.pose.position
        with self.lock:
            self.truth.append((m.header.stamp.to_sec(), p.x, p.y, -p.z,
                               heading_from_quat(m.pose.pose.orientation)))

    def on_odom(self, m):
        p = m.pose.pose.position
        with self.lock:
            self.odom.append((time.time(), p.x, p.y))

    def on_helm(self, m):
        with self.lock:
            self.helm.append((time.time(), m))

    def on_release(self, _):
        with self.lock:
            self.release.append(time.time())

    def on_fs(self, m):
        with self.lock:
            self.fs.append((time.time(), m.backseat_commanding, m.mode))

    def on_diag(self, m):
        for s in m.status:
            if s.name.endswith(": MOOSDB link"):
                with self.lock:
                    self.diag = {kv.key: kv.value for kv in s.values}

    def post(self, key, value):
        self.moos.post(key, value)

    def latest(self, key):
        return self.moos.latest(key)

    def truth_at(self, t):
        with self.lock:
            tr = list(self.truth)
        best = min(tr, key=lambda r: abs(r[0] - t)) if tr else None
        return best if best and abs(best[0] - t) < 0.2 else None

    def wait(self, pred, timeout):
        return wait_until(pred, timeout, rospy.is_shutdown)

    def test_moos_bridge(self):
        # --- 1. navigation out --------------------------------------------------------------
        self.assertTrue(self.wait(lambda: self.latest("NAV_X") is not None, 90.0),
                        "no NAV_X reached the pymoos2 client within 90 s")
        t_nav = time.time()
        time.sleep(rospy.get_param("~nav_phase_s"))
        with self.lock:
            mail = [d for d in self.mail if d["rx"] >= t_nav]
            odom = list(self.odom)
        xs = [d for d in mail if d["key"] == "NAV_X"]
        ys = {round(d["t"], 6): d for d in mail if d["key"] == "NAV_Y"}
        errs, bridge_errs, n_pairs = [], [], 0
        for dx in xs:
            dy = ys.get(round(dx["t"], 6))
            if dy is None:
                continue
            n_pairs += 1
            tr = self.truth_at(dx["t"])  # MOOS time = UNIX time here (same host, skew off)
            if tr:
                errs.append(math.hypot(dx["v"] - tr[1], dy["v"] - tr[2]))
            prior = [o for o in odom if o[0] <= dx["rx"]]
            if prior:
                o = prior[-1]
                bridge_errs.append(math.hypot(dx["v"] - o[1], dy["v"] - o[2]))
        with self.lock:
            n_truth = sum(1 for r in self.truth if r[0] >= t_nav)
        lags = sorted(d["rx"] - d["t"] for d in xs)
        counts = ("in %.0f s: %d NAV_X, %d NAV_Y, %d pairs, %d matched to truth (%d truth "
                  "messages, %d odometry); NAV_X receipt lag p50 %.3f s, max %.3f s"
                  % (time.time() - t_nav, len(xs), len(ys), n_pairs, len(errs), n_truth,
                     sum(1 for o in odom if o[0] >= t_nav),
                     lags[len(lags) // 2] if lags else float("nan"),
                     lags[-1] if lags else float("nan")))
        print("[moos_system] " + counts)
        self.assertGreater(len(errs), 100, "too few NAV_X/NAV_Y pairs matched to truth: " + counts)
        # The bridge stamps one fix's postings with one time (a reader pairs them by it).
        self.assertGreaterEqual(n_pairs, len(xs) - 2, "NAV_X without a NAV_Y of its time: " + counts)
        rmse = math.sqrt(sum(e * e for e in errs) / len(errs))
        bridge_p95 = sorted(bridge_errs)[int(0.95 * len(bridge_errs))]
        print("[moos_system] NAV_X/NAV_Y vs truth: %d samples, RMSE %.2f m, max %.2f m; vs "
              "can_nav/odom p95 %.3f m, max %.3f m"
              % (len(errs), rmse, max(errs), bridge_p95, max(bridge_errs)))
        self.assertLess(rmse, rospy.get_param("~max_nav_rmse_m"))
        self.assertLess(bridge_p95, rospy.get_param("~max_bridge_error_m"))
        for key in ("NAV_LAT", "NAV_LONG", "NAV_DEPTH", "NAV_HEADING", "NAV_YAW", "NAV_SPEED"):
            d = self.latest(key)
            self.assertIsNotNone(d, key)
            self.assertTrue(math.isfinite(d["v"]), key)
            self.assertEqual(d["src"], "can_dyn_bridge")
        h = self.latest("NAV_HEADING")["v"]
        self.assertTrue(0.0 <= h < 360.0)
        self.assertAlmostEqual(self.latest("NAV_YAW")["v"],
                               math.radians(-ang_diff(h, 0.0)), delta=0.2)
        st = self.latest("CAN_NAV_STATUS")
        self.assertIsNotNone(st)
        self.assertIn("sigma_major=", st["s"])
        self.assertIn("estimator=can_dyn", st["s"])
        with self.lock:
            self.assertEqual(len(self.helm), 0, "helm commands before any DRIVE")

        # --- 2. turn to heading + 90 deg --------------------------------------------------
        target = (h + 90.0) % 360.0
        depth = 4.0
        t0 = time.time()
        reached = None
        log = []
        while time.time() - t0 < rospy.get_param("~turn_phase_s"):
            self.post("IVPHELM_STATE", "DRIVE")
            self.post("DESIRED_HEADING", target)
            self.post("DESIRED_SPEED", 1.3)
            self.post("DESIRED_DEPTH", depth)
            time.sleep(0.5)
            tr = self.truth_at(time.time())
            if tr:
                log.append((time.time() - t0, tr[3], tr[4]))
                if reached is None and abs(ang_diff(tr[4], target)) < 15.0:
                    reached = time.time() - t0
        final = log[-1]
        last20 = [r for r in log if r[0] > log[-1][0] - 20.0]
        hdg_err = max(abs(ang_diff(r[2], target)) for r in last20)
        dep_err = max(abs(r[1] - depth) for r in last20)
        with self.lock:
            n_helm = len(self.helm)
            fs20 = [f for f in self.fs if f[0] > time.time() - 20.0]
        print("[moos_system] turn %.2f -> %.2f deg: within 15 deg after %s s; final heading "
              "%.2f deg (error %.2f), last 20 s max heading error %.2f deg, max depth error "
              "%.3f m (DESIRED_DEPTH %.1f m, the mission's 3 m); %d helm commands; backseat "
              "commanding in %d/%d frontseat reports"
              % (h, target, reached, final[2], ang_diff(final[2], target), hdg_err, dep_err,
                 depth, n_helm, sum(1 for f in fs20 if f[1]), len(fs20)))
        # The frontseat flies our set-point, not its mission (which holds 3 m).
        self.assertGreater(len(fs20), 5)
        self.assertTrue(all(f[1] for f in fs20), "backseat not commanding during DRIVE")
        self.assertGreater(n_helm, 20)
        self.assertLess(abs(ang_diff(final[2], target)), rospy.get_param("~max_heading_error_deg"))
        self.assertLess(hdg_err, rospy.get_param("~max_heading_error_deg"))
        self.assertLess(dep_err, rospy.get_param("~max_depth_error_m"))

        # --- 3. kill MOOSDB: release; restart: reconnect -----------------------------------
        with self.lock:
            n_rel = len(self.release)
            connects = int(self.diag.get("connects", "0"))
        t_kill = time.time()
        self.stop_db()
        timeout = rospy.get_param("~helm_timeout_s")
        self.assertTrue(self.wait(lambda: len(self.release) > n_rel, timeout + 2.0),
                        "no helm/release after the MOOSDB died")
        t_rel = self.release[n_rel] - t_kill
        time.sleep(1.0)
        with self.lock:
            late = [c for c in self.helm if c[0] > self.release[n_rel] + 0.05]
        print("[moos_system] MOOSDB killed: helm/release after %.3f s; %d helm commands after "
              "it" % (t_rel, len(late)))
        self.assertLess(t_rel, timeout)
        self.assertEqual(len(late), 0)
        with self.lock:
            after = [f for f in self.fs if f[0] > self.release[n_rel] + 0.5]
        self.assertTrue(after and not any(f[1] for f in after),
                        "the iver3 driver still forwards after the release")
        time.sleep(2.0)
        t_start = time.time()
        self.start_db()
        ok = self.wait(lambda: int(self.diag.get("connects", "0")) > connects and
                       self.diag.get("connected") == "true", 20.0)
        t_re = time.time() - t_start
        self.assertTrue(ok, "the bridge did not reconnect within 20 s of the MOOSDB restart")
        n_mail = len(self.mail)
        got = self.wait(lambda: any(d["key"] == "NAV_X" for d in self.mail[n_mail:]), 20.0)
        print("[moos_system] MOOSDB restarted: bridge reconnected within %.1f s (diagnostics "
              "at 1 Hz); NAV_X flowing again: %s" % (t_re, got))
        self.assertTrue(got)


if __name__ == "__main__":
    rospy.init_node("moos_system_test")
    rostest.rosrun("can_bringup", "moos_system", MoosSystem, sys.argv)
