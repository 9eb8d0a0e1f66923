#!/usr/bin/env python3
"""A real MOOS-IvP helm drives the simulated vehicle through moos_bridge (moos_helm.test).

Starts a MOOSDB and pHelmIvP (bare names: run_moos_ivp_test.py puts MOOS-IvP's bin/ on PATH)
with moos_helm.moos and moos_helm.bhv, waits for the bridge's NAV_X, deploys the helm
(DEPLOY=true, MOOS_MANUAL_OVERRIDE=false, posted by a pymoos2 client) and checks, against the
simulator's truth:
  1. the survey's endflag (SURVEY_DONE=true, from pHelmIvP) is posted within survey_timeout_s;
  2. the true track passes within max_waypoint_miss_m of each waypoint, in the survey's order
     (the .bhv's points, converted from the MOOS grid to the map frame at the sim origin);
  3. the true depth holds the BHV_ConstantDepth depth within max_depth_error_m from 10 s after
     it first came within 0.5 m;
  4. the backseat commanded the frontseat throughout, and neither the bridge's helm gate nor
     the iver3 driver's helm safety checks refused anything.
"""
import math
import os
import re
import shutil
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

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "moos"))
from moos_child import MoosChild, wait_until  # noqa: E402

# WGS-84, as the MOOS grid (moos_bridge's README) and GeographicLib's LocalCartesian use it.
WGS84_A = 6378137.0
WGS84_B = 6356752.0
WGS84_F = 1.0 / 298.257223563


def parse_moos_file(path):
    """Global "key = value" lines of a .moos file (comments dropped)."""
    out = {}
    depth = 0
    for line in open(path):
        line = line.split("//")[0].strip()
        depth += line.count("{") - line.count("}")
        if depth == 0 and "=" in line:
            k, v = line.split("=", 1)
            out[k.strip()] = v.strip()
    return out


def parse_bhv_file(path):
    """[(behaviour type, {param: value})] of a .bhv file; the first value of a repeated key."""
    text = "\n".join(line.split("//")[0] for line in open(path))
    out = []
    for kind, body in re.findall(r"Behavior\s*=\s*(\w+)\s*\{([^}]*)\}", text):
        params = {}
        for line in body.splitlines():
            if "=" in line:
                k, v = line.split("=", 1)
                params.setdefault(k.strip().lower(), v.strip())
        out.append((kind, params))
    return out


def grid_radius(phi):
    t2 = math.tan(phi) ** 2
    return WGS84_B * math.sqrt(1.0 + t2) / math.sqrt((WGS84_B / WGS84_A) ** 2 + t2)


def grid_to_latlon(x, y, lat0_deg, lon0_deg):
    """Inverse of MOOS-IvP's local grid (moos_bridge's README gives the forward formula); the
    radius depends on the latitude sought, so it is solved by fixed-point iteration."""
    phi0, lam0 = math.radians(lat0_deg), math.radians(lon0_deg)
    phi = phi0
    for _ in range(20):
        phi = phi0 + math.asin(y / grid_radius(phi))
    lam = lam0 + math.asin(x / (grid_radius(phi) * math.cos(phi)))
    return math.degrees(phi), math.degrees(lam)


def latlon_to_map(lat_deg, lon_deg, lat0_deg, lon0_deg):
    """East, north (m) in the map frame: the tangent plane at the origin, with WGS-84's radii of
    curvature there (within millimetres of LocalCartesian at the survey's hundred metres)."""
    e2 = WGS84_F * (2.0 - WGS84_F)
    s = math.sin(math.radians(lat0_deg))
    w = math.sqrt(1.0 - e2 * s * s)
    meridian = WGS84_A * (1.0 - e2) / w ** 3
    normal = WGS84_A / w
    return (math.radians(lon_deg - lon0_deg) * normal * math.cos(math.radians(lat0_deg)),
            math.radians(lat_deg - lat0_deg) * meridian)


def parse_points(spec):
    return [tuple(float(c) for c in p.split(",")) for p in spec.split(":")]


class MoosHelm(unittest.TestCase):
    def setUp(self):
        self.port = int(rospy.get_param("~moos_port"))
        self.py = rospy.get_param("~venv_python")
        self.moos_file = rospy.get_param("~mission", os.path.join(HERE, "moos_helm.moos"))
        self.bhv_file = rospy.get_param("~behaviors", os.path.join(HERE, "moos_helm.bhv"))
        self.lock = threading.Lock()
        self.truth = []  # (wall s, east, north, depth)
        self.helm = []  # wall s of each helm/command
        self.fs = []  # (wall s, backseat_commanding, mode)
        self.diag = {}  # status name suffix -> {key: value}
        rospy.Subscriber("/sim/vehicle/truth", Odometry, self.on_truth)
        rospy.Subscriber("/helm/command", HelmCommand, self.on_helm)
        rospy.Subscriber("/frontseat/status", FrontseatStatus, self.on_fs)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag)
        self.dir = tempfile.mkdtemp(prefix="moos_helm_")
        with open(self.moos_file) as f:
            mission = f.read().replace("$(MOOS_PORT)", str(self.port))
        self.mission = os.path.join(self.dir, "moos_helm.moos")
        with open(self.mission, "w") as f:
            f.write(mission)
        self.procs = []
        self.t_start = time.time()
        self.start("MOOSDB", [self.mission])
        self.start("pHelmIvP", [self.mission, os.path.abspath(self.bhv_file)])
        self.moos = MoosChild(self.py, self.port, "moos_helm_test",
                              ["SURVEY_DONE", "IVPHELM_STATE", "IVPHELM_ALLSTOP", "WPT_STAT",
                               "BHV_ERROR", "BHV_WARNING", "NAV_X", "NAV_Y", "DESIRED_HEADING",
                               "DESIRED_SPEED", "DESIRED_DEPTH"], lock=self.lock)

    def start(self, app, args):
        # A bare name, found on PATH: MOOS-IvP apps take their argv[0] as their name.
        log = open(os.path.join(self.dir, app + ".log"), "w")
        self.procs.append((app, log, subprocess.Popen([app] + args, cwd=self.dir, stdout=log,
                                                      stderr=subprocess.STDOUT)))

    def tearDown(self):
        self.moos.close()
        for app, log, p in reversed(self.procs):
            if p.poll() is None:
                p.kill()
            p.wait()
            log.close()
        shutil.rmtree(self.dir, ignore_errors=True)

    def on_truth(self, m):
        p = m.pose.pose.position
        with self.lock:
            self.truth.append((time.time(), p.x, p.y, -p.z))

    def on_helm(self, _):
        with self.lock:
            self.helm.append(time.time())

    def on_fs(self, m):
        with self.lock:
            self.fs.append((time.time(), m.backseat_commanding, m.mode))

    def on_diag(self, m):
        for s in m.status:
            for suffix in (": helm", ": frontseat link"):
                if s.name.endswith(suffix):
                    with self.lock:
                        self.diag[suffix] = {kv.key: kv.value for kv in s.values}

    def wait(self, pred, timeout_s):
        return wait_until(pred, timeout_s, rospy.is_shutdown)

    def last_string(self, key):
        d = self.moos.latest(key)
        return d.get("s") if d else None

    def state(self):
        """What the helm and the vehicle were doing, for failure messages."""
        with self.lock:
            tr = self.truth[-1] if self.truth else None
            gate = dict(self.diag.get(": helm", {}))
        dead = [a for a, _, p in self.procs if p.poll() is not None]
        return ("IVPHELM_STATE=%s, IVPHELM_ALLSTOP=%s, WPT_STAT=%s, BHV_ERROR=%s, truth %s, "
                "bridge gate %s (%s), exited: %s" % (
                    self.last_string("IVPHELM_STATE"), self.last_string("IVPHELM_ALLSTOP"),
                    self.last_string("WPT_STAT"), self.last_string("BHV_ERROR"),
                    "(%.1f E, %.1f N, %.1f m deep)" % tr[1:] if tr else "none",
                    gate.get("gate_reason"), gate.get("forwarding"), dead or "none"))

    def refusals(self):
        with self.lock:
            gate = dict(self.diag.get(": helm", {}))
            link = dict(self.diag.get(": frontseat link", {}))
        return ({k: v for k, v in gate.items() if k.startswith("refused/")},
                int(link.get("commands_refused", "0")), int(link.get("acks_error", "0")))

    def test_helm_survey(self):
        moos = parse_moos_file(self.mission)
        lat0, lon0 = float(moos["LatOrigin"]), float(moos["LongOrigin"])
        sim_lat = rospy.get_param("/frontseat_sim/map_origin/latitude_deg")
        sim_lon = rospy.get_param("/frontseat_sim/map_origin/longitude_deg")
        self.assertAlmostEqual(lat0, sim_lat, places=9, msg="LatOrigin is not the sim origin")
        self.assertAlmostEqual(lon0, sim_lon, places=9, msg="LongOrigin is not the sim origin")
        bhvs = dict(parse_bhv_file(self.bhv_file))
        survey, hold = bhvs["BHV_Waypoint"], bhvs["BHV_ConstantDepth"]
        self.assertEqual(survey["endflag"].replace(" ", ""), "SURVEY_DONE=true")
        grid_pts = parse_points(survey["points"])
        wpts = [latlon_to_map(*grid_to_latlon(x, y, lat0, lon0), lat0, lon0)
                for x, y in grid_pts]
        depth = float(hold["depth"])

        nav_timeout = rospy.get_param("~nav_timeout_s")
        self.assertTrue(self.wait(lambda: self.moos.latest("NAV_X") is not None, nav_timeout),
                        "no NAV_X from the bridge within %.0f s: %s" % (nav_timeout, self.state()))
        self.assertTrue(self.wait(lambda: self.last_string("IVPHELM_STATE") == "PARK", 20.0),
                        "pHelmIvP not parked and alive: " + self.state())
        with self.lock:
            self.assertEqual(len(self.helm), 0, "helm commands while the helm was parked")
        _, refused0, nacks0 = self.refusals()
        t_deploy = time.time()
        self.moos.post("DEPLOY", "true")
        self.moos.post("MOOS_MANUAL_OVERRIDE", "false")
        self.assertTrue(self.wait(lambda: self.last_string("IVPHELM_STATE") == "DRIVE", 10.0),
                        "the helm did not go to DRIVE: " + self.state())
        with self.lock:
            tr = self.truth[-1]
        print("[moos_helm] deployed %.1f s after NAV_X wait began, at (%.1f E, %.1f N)"
              % (t_deploy - self.t_start, tr[1], tr[2]))
        timeout = rospy.get_param("~survey_timeout_s")
        done = self.wait(lambda: self.moos.received("SURVEY_DONE", t_deploy), timeout)
        t_done = time.time()
        self.assertTrue(done, "no SURVEY_DONE within %.0f s of DEPLOY: %s" % (timeout,
                                                                          self.state()))
        flag = self.moos.received("SURVEY_DONE", t_deploy)[0]
        self.assertEqual(flag.get("s"), "true")
        self.assertEqual(flag["src"], "pHelmIvP")
        # Diagnostics come at 1 Hz: wait for one that covers the whole survey.
        time.sleep(1.5)

        with self.lock:
            track = [r for r in self.truth if t_deploy <= r[0] <= t_done]
            fs = [f for f in self.fs if t_deploy + 5.0 <= f[0] <= t_done]
            n_helm = len([t for t in self.helm if t >= t_deploy])
        self.assertGreater(len(track), 100)
        closest = []
        for (x, y), (e, n) in zip(grid_pts, wpts):
            d, t = min((math.hypot(r[1] - e, r[2] - n), r[0]) for r in track)
            closest.append((d, t))
            print("[moos_helm] waypoint (%.0f, %.0f) grid = (%.2f E, %.2f N) map: true track "
                  "within %.2f m, %.1f s after DEPLOY" % (x, y, e, n, d, t - t_deploy))
        reached = [r for r in track if abs(r[3] - depth) < 0.5]
        t_depth = reached[0][0] if reached else t_done
        # The depth loop's own settling after the dive is not what the behaviour holds.
        held = [r for r in track if r[0] >= t_depth + 10.0]
        dep_err = max(abs(r[3] - depth) for r in held) if held else float("nan")
        gate_refused, refused, nacks = self.refusals()
        print("[moos_helm] SURVEY_DONE %.1f s after DEPLOY; depth %.1f m reached after %.1f s, "
              "then (from 10 s on) held within %.2f m; %d helm commands; backseat commanding "
              "in %d/%d frontseat reports; bridge refusals %s; iver3 refusals %d, NACKs %d"
              % (t_done - t_deploy, depth, t_depth - t_deploy, dep_err, n_helm,
                 sum(1 for f in fs if f[1]), len(fs), gate_refused or "none",
                 refused - refused0, nacks - nacks0))
        miss = rospy.get_param("~max_waypoint_miss_m")
        for (x, y), (d, _) in zip(grid_pts, closest):
            self.assertLessEqual(d, miss, "the true track missed waypoint (%.0f, %.0f) by %.2f m"
                                 % (x, y, d))
        times = [t for _, t in closest]
        self.assertEqual(times, sorted(times), "waypoints passed out of order")
        self.assertTrue(reached, "the vehicle never reached %.1f m depth" % depth)
        self.assertLess(dep_err, rospy.get_param("~max_depth_error_m"))
        self.assertGreater(len(fs), 10)
        self.assertTrue(all(f[1] for f in fs), "the backseat stopped commanding during the survey")
        self.assertGreater(n_helm, 100)
        self.assertEqual(gate_refused, {}, "the bridge refused helm values")
        self.assertEqual(refused - refused0, 0, "the iver3 driver refused helm commands")
        self.assertEqual(nacks - nacks0, 0, "the frontseat NACKed helm commands")


if __name__ == "__main__":
    rospy.init_node("moos_helm_test")
    rostest.rosrun("can_bringup", "moos_helm", MoosHelm, sys.argv)
