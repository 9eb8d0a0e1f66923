#!/usr/bin/env python3
"""Measure fleet_sim.launch (a measurement, it asserts nothing): CPU and memory of every process
it starts, grouped by kind, and whether the simulators keep real time.

Starts `roslaunch can_bringup fleet_sim.launch vehicles:=N` on its own master port, waits
--warmup-s, then over --sample-s reads each process's CPU ticks and resident memory from /proc
(CPU % of one core over the window; peak RSS = VmHWM) and, on ROS, counts each vehicle's truth
messages (rate, largest gap) and the ship modem's TDMA re-syncs. Run it in a sourced workspace:
  fleet_resources.py --vehicles 3 [--warmup-s 60] [--sample-s 120] [--out FILE.json]
The load average is printed too: other work on the machine inflates the figures.
"""
import argparse
import collections
import json
import os
import signal
import subprocess
import sys
import threading
import time

TICK = os.sysconf('SC_CLK_TCK')


def descendants(root):
    kids = collections.defaultdict(list)
    for d in os.listdir('/proc'):
        if not d.isdigit():
            continue
        try:
            with open('/proc/%s/stat' % d) as f:
                ppid = int(f.read().rsplit(')', 1)[1].split()[1])
            kids[ppid].append(int(d))
        except (OSError, IndexError, ValueError):
            pass
    out, todo = [], [root]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(kids.get(p, []))
    return out


def sample(pid):
    """(cpu ticks, rss kB, peak rss kB, kind) of one process, or None once it is gone."""
    try:
        with open('/proc/%d/stat' % pid) as f:
            fields = f.read().rsplit(')', 1)[1].split()
        ticks = int(fields[11]) + int(fields[12])  # utime + stime
        status = {}
        with open('/proc/%d/status' % pid) as f:
            for line in f:
                k, _, v = line.partition(':')
                status[k] = v.strip()
        with open('/proc/%d/cmdline' % pid) as f:
            args = f.read().split('\0')
    except OSError:
        return None
    return ticks, kb(status.get('VmRSS')), kb(status.get('VmHWM')), kind(args)


def kb(v):
    return int(v.split()[0]) if v else 0


def kind(args):
    exe = os.path.basename(args[0]) if args and args[0] else '?'
    if exe.startswith('python'):
        exe = os.path.basename(args[1]) if len(args) > 1 else exe
    if exe == 'nodelet' and 'manager' in args:
        exe = 'nodelet manager (iver3 + modem + can_nav)'
    return exe


class Watch(object):
    """Truth rate and gaps per vehicle, and the ship modem's TDMA counters, on ROS."""

    def __init__(self, n):
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        rospy.init_node('fleet_resources', anonymous=True, disable_signals=True)
        self.lock = threading.Lock()
        self.stamps = {('auv%d' % k): [] for k in range(1, n + 1)}
        self.ship = {}
        self.on = False
        for name in self.stamps:
            rospy.Subscriber('/%s/sim/vehicle/truth' % name, Odometry,
                             lambda m, name=name: self.truth(name, m), queue_size=100)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.diag, queue_size=50)

    def truth(self, name, m):
        if self.on:
            with self.lock:
                self.stamps[name].append(m.header.stamp.to_sec())

    def diag(self, m):
        for s in m.status:
            if s.name.endswith('ship_modem'):
                with self.lock:
                    self.ship = {kv.key: kv.value for kv in s.values}

    def report(self):
        with self.lock:
            out = {}
            for name, ts in self.stamps.items():
                gaps = [b - a for a, b in zip(ts, ts[1:])]
                out[name] = {'truth_rate_hz': (len(ts) - 1) / (ts[-1] - ts[0]) if len(ts) > 1
                             else 0.0, 'truth_max_gap_s': max(gaps) if gaps else None}
            return out, dict(self.ship)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--vehicles', type=int, required=True)
    ap.add_argument('--warmup-s', type=float, default=60.0)
    ap.add_argument('--sample-s', type=float, default=120.0)
    ap.add_argument('--port', type=int, default=0, help='master port (default 11500 + N)')
    ap.add_argument('--out', default='')
    a = ap.parse_args()
    port = a.port or 11500 + a.vehicles
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    os.environ['ROS_MASTER_URI'] = env['ROS_MASTER_URI']
    log = open('/tmp/fleet_resources_%d.log' % a.vehicles, 'w')
    launch = subprocess.Popen(['roslaunch', '-p', str(port), 'can_bringup', 'fleet_sim.launch',
                               'vehicles:=%d' % a.vehicles], stdout=log, stderr=subprocess.STDOUT,
                              env=env, start_new_session=True)
    try:
        time.sleep(5.0)
        watch = Watch(a.vehicles)
        time.sleep(max(0.0, a.warmup_s - 5.0))
        before = {p: sample(p) for p in descendants(launch.pid)}
        watch.on = True
        t0 = time.time()
        load0 = os.getloadavg()
        time.sleep(a.sample_s)
        wall = time.time() - t0
        after = {p: sample(p) for p in descendants(launch.pid)}
        watch.on = False
        groups = collections.defaultdict(lambda: {'processes': 0, 'cpu_percent': 0.0,
                                                  'rss_mb': 0.0, 'peak_rss_mb': 0.0})
        for p, s1 in after.items():
            s0 = before.get(p)
            if s1 is None or s0 is None:
                continue
            g = groups[s1[3]]
            g['processes'] += 1
            g['cpu_percent'] += 100.0 * (s1[0] - s0[0]) / TICK / wall
            g['rss_mb'] += s1[1] / 1024.0
            g['peak_rss_mb'] += s1[2] / 1024.0
        total = {k: sum(g[k] for g in groups.values())
                 for k in ('processes', 'cpu_percent', 'rss_mb', 'peak_rss_mb')}
        realtime, ship = watch.report()
        res = {'vehicles': a.vehicles, 'sample_s': wall, 'loadavg_1_5_15': load0,
               'cpu_cores': os.cpu_count(), 'by_kind': groups, 'total': total,
               'realtime': realtime,
               'ship_modem': {k: ship.get(k) for k in ('tdma_slots_fired', 'tdma_resyncs',
                                                       'uplink_rx', 'uplink_empty',
                                                       'can_tx')}}
        text = json.dumps(res, indent=2, sort_keys=True)
        print(text)
        if a.out:
            with open(a.out, 'w') as f:
                f.write(text + '\n')
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)
    return 0


if __name__ == '__main__':
    sys.exit(main())
