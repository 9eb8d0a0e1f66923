#!/usr/bin/env python3
"""fleet_system.test's checker: fleet_sim.launch with N vehicles against the simulator's truth.

For each vehicle auvK it interpolates /auvK/sim/vehicle/truth at the stamp of every
/auvK/can_nav/odom message and takes the XY RMSE over [window_start_s, window_end_s] after the
first truth message. Real time is judged on the simulators' own output: each frontseat
simulator's truth keeps its rate with no long gap, and the ship modem's TDMA slots fire on time
(no re-sync). With can_fleet's uplink on (~check_topside), each vehicle's status reports must
reach the ship's topside: a fix at least every 2 cycles after the first minute, each within
1 m of the vehicle's own /auvK/can_nav/fix at the fix's stamp, and at most one cycle + 5 s old
on arrival. The figures go to stdout and, as JSON, to ~results_file.
"""
import bisect
import json
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from sensor_msgs.msg import NavSatFix

PKG = 'can_bringup'


class Vehicle(object):
    def __init__(self, name):
        self.name = name
        self.lock = threading.Lock()
        self.truth_t, self.truth_x, self.truth_y = [], [], []
        self.odom = []  # (stamp s, x, y)
        self.non_finite = 0
        self.wrong_frame = 0
        rospy.Subscriber('/%s/sim/vehicle/truth' % name, Odometry, self.on_truth, queue_size=200)
        rospy.Subscriber('/%s/can_nav/odom' % name, Odometry, self.on_odom, queue_size=200)

    def on_truth(self, m):
        with self.lock:
            self.truth_t.append(m.header.stamp.to_sec())
            self.truth_x.append(m.pose.pose.position.x)
            self.truth_y.append(m.pose.pose.position.y)

    def on_odom(self, m):
        p = m.pose.pose.position
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            self.non_finite += 1
            return
        if m.header.frame_id != 'map':
            self.wrong_frame += 1
        with self.lock:
            self.odom.append((m.header.stamp.to_sec(), p.x, p.y))

    def truth_at(self, t):
        i = bisect.bisect_left(self.truth_t, t)
        if i == 0 or i >= len(self.truth_t):
            return None
        t0, t1 = self.truth_t[i - 1], self.truth_t[i]
        f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
        return (self.truth_x[i - 1] + f * (self.truth_x[i] - self.truth_x[i - 1]),
                self.truth_y[i - 1] + f * (self.truth_y[i] - self.truth_y[i - 1]))

    def score(self, start, end):
        with self.lock:
            se, n, worst = 0.0, 0, 0.0
            for t, x, y in self.odom:
                if t < start or t > end:
                    continue
                tr = self.truth_at(t)
                if tr is None:
                    continue
                e2 = (x - tr[0]) ** 2 + (y - tr[1]) ** 2
                se += e2
                worst = max(worst, math.sqrt(e2))
                n += 1
            ts = [t for t in self.truth_t if start <= t <= end]
            gaps = [b - a for a, b in zip(ts, ts[1:])]
        return {
            'samples': n,
            'rmse_m': math.sqrt(se / n) if n else float('nan'),
            'max_error_m': worst,
            'truth_rate_hz': (len(ts) - 1) / (ts[-1] - ts[0]) if len(ts) > 1 else 0.0,
            'truth_max_gap_s': max(gaps) if gaps else float('inf'),
        }


class ShipDiagnostics(object):
    """The ship modem's TDMA counters, from its /diagnostics status."""

    def __init__(self):
        self.values = {}
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=50)

    def on_diag(self, m):
        for s in m.status:
            if s.name.endswith('ship_modem'):
                self.values = {kv.key: kv.value for kv in s.values}


# WGS-84, for metres between two nearby fixes (the local radii; centimetres over a dive).
_A, _F = 6378137.0, 1.0 / 298.257223563
_E2 = _F * (2.0 - _F)


def metres_between(lat0, lon0, lat1, lon1):
    phi = math.radians(lat0)
    w = 1.0 - _E2 * math.sin(phi) ** 2
    meridian = _A * (1.0 - _E2) / w ** 1.5
    normal = _A / math.sqrt(w)
    dn = math.radians(lat1 - lat0) * meridian
    de = math.radians(lon1 - lon0) * normal * math.cos(phi)
    return math.hypot(dn, de)


class Topside(object):
    """What the ship's topside reports of a vehicle, beside the vehicle's own fix."""

    def __init__(self, name):
        self.name = name
        self.lock = threading.Lock()
        self.own = []      # (stamp s, lat, lon) of /auvK/can_nav/fix
        self.reports = []  # (stamp s, lat, lon, arrival wall s) of /ship/topside/auvK/fix
        rospy.Subscriber('/%s/can_nav/fix' % name, NavSatFix, self.on_own, queue_size=200)
        rospy.Subscriber('/ship/topside/%s/fix' % name, NavSatFix, self.on_report, queue_size=20)

    def on_own(self, m):
        with self.lock:
            self.own.append((m.header.stamp.to_sec(), m.latitude, m.longitude))

    def on_report(self, m):
        with self.lock:
            self.reports.append((m.header.stamp.to_sec(), m.latitude, m.longitude, time.time()))

    def own_at(self, t):
        ts = [o[0] for o in self.own]
        i = bisect.bisect_left(ts, t)
        if i == 0 or i >= len(ts):
            return None
        (t0, a0, b0), (t1, a1, b1) = self.own[i - 1], self.own[i]
        f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
        return a0 + f * (a1 - a0), b0 + f * (b1 - b0)

    def own_same_time(self, t, tol=0.002):
        """The vehicle's own fixes stamped within tol of t (the packet keeps 1 ms). can_nav
        may publish two at one stamp, before and after a range it fuses at once."""
        return [(a, b) for ts, a, b in self.own if abs(ts - t) <= tol]

    def summary(self, wall_first_minute, wall_end):
        with self.lock:
            reps = list(self.reports)
        offsets, ages = [], []
        for stamp, lat, lon, wall in reps:
            same = self.own_same_time(stamp)
            if same:
                # The report is one of them: the nearest.
                offsets.append(min(metres_between(a, b, lat, lon) for a, b in same))
            else:
                own = self.own_at(stamp)
                if own is not None:
                    offsets.append(metres_between(own[0], own[1], lat, lon))
            ages.append(wall - stamp)
        arrivals = [wall_first_minute] + [r[3] for r in reps if r[3] > wall_first_minute] + \
            [wall_end]
        gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
        return {'reports': len(reps), 'matched': len(offsets),
                'max_offset_from_own_m': max(offsets) if offsets else float('nan'),
                'max_age_on_arrival_s': max(ages) if ages else float('nan'),
                'max_gap_after_first_minute_s': max(gaps) if gaps else float('inf')}


class FleetSystem(unittest.TestCase):
    def test_fleet_navigates_each_vehicle(self):
        n = rospy.get_param('~vehicles', 3)
        duration = rospy.get_param('~duration_s', 330.0)
        w0 = rospy.get_param('~window_start_s', 60.0)
        w1 = rospy.get_param('~window_end_s', 300.0)
        max_rmse = rospy.get_param('~max_rmse_m', 5.0)
        one_vehicle_rmse = rospy.get_param('~one_vehicle_rmse_m', 0.0)
        max_ratio = rospy.get_param('~max_ratio_to_one_vehicle', 1.5)
        min_rate = rospy.get_param('~min_truth_rate_hz', 9.0)
        max_gap = rospy.get_param('~max_truth_gap_s', 0.5)
        results_file = rospy.get_param('~results_file', '')
        vehicles = [Vehicle('auv%d' % k) for k in range(1, n + 1)]
        ship = ShipDiagnostics()
        # The cycle the ship's modem driver runs (fleet_sim.launch picks it for N vehicles).
        cycle = rospy.get_param('/ship/ship_modem/tdma/cycle_s')
        check_topside = rospy.get_param('~check_topside', False)
        topsides = [Topside('auv%d' % k) for k in range(1, n + 1)] if check_topside else []
        wall0 = time.time()
        while not rospy.is_shutdown() and time.time() - wall0 < duration:
            time.sleep(0.5)
        t0 = min((v.truth_t[0] for v in vehicles if v.truth_t), default=None)
        self.assertIsNotNone(t0, 'no truth from any vehicle')
        res = {'vehicles': n, 'window_s': [w0, w1], 'wall_s': time.time() - wall0,
               'per_vehicle': {}, 'ship_modem': dict(ship.values)}
        for v in vehicles:
            res['per_vehicle'][v.name] = v.score(t0 + w0, t0 + w1)
        # truth stamps are wall-clock UTC (the simulators run in wall time), so the first
        # minute ends at t0 + 60 s on the arrival clock too.
        for ts in topsides:
            res['per_vehicle'][ts.name]['topside'] = ts.summary(t0 + 60.0, time.time())
        rmses = [r['rmse_m'] for r in res['per_vehicle'].values()]
        res['worst_rmse_m'] = max(rmses)
        if one_vehicle_rmse > 0.0:
            res['ratio_to_one_vehicle'] = res['worst_rmse_m'] / one_vehicle_rmse
        text = json.dumps(res, indent=2, sort_keys=True)
        print('[fleet] ' + text.replace('\n', '\n[fleet] '))
        sys.stdout.flush()
        if results_file:
            with open(results_file, 'w') as f:
                f.write(text + '\n')
        for v in vehicles:
            r = res['per_vehicle'][v.name]
            self.assertEqual(0, v.non_finite, '%s published non-finite odometry' % v.name)
            self.assertEqual(0, v.wrong_frame, '%s odometry not in map' % v.name)
            self.assertGreater(r['samples'], 100, '%s: too few scored samples' % v.name)
            self.assertLessEqual(r['rmse_m'], max_rmse, '%s XY RMSE' % v.name)
            self.assertGreaterEqual(r['truth_rate_hz'], min_rate, '%s simulator slow' % v.name)
            self.assertLessEqual(r['truth_max_gap_s'], max_gap, '%s simulator stalled' % v.name)
        if one_vehicle_rmse > 0.0:
            self.assertLessEqual(res['ratio_to_one_vehicle'], max_ratio)
        for ts in topsides:
            r = res['per_vehicle'][ts.name]['topside']
            self.assertGreater(r['matched'], 0, '%s: no topside fix matched its own' % ts.name)
            self.assertLessEqual(r['max_gap_after_first_minute_s'], 2.0 * cycle,
                                 '%s: topside fixes more than 2 cycles apart' % ts.name)
            self.assertLessEqual(r['max_offset_from_own_m'], 1.0,
                                 '%s: topside fix off its own estimate' % ts.name)
            self.assertLessEqual(r['max_age_on_arrival_s'], cycle + 5.0,
                                 '%s: topside fix too old on arrival' % ts.name)
        self.assertEqual('0', ship.values.get('tdma_resyncs'), 'ship TDMA slots ran late')
        self.assertGreater(int(ship.values.get('tdma_slots_fired', '0')), 0)


if __name__ == '__main__':
    rospy.init_node('fleet_system_check')
    rostest.rosrun(PKG, 'fleet_system', FleetSystem, sys.argv)
