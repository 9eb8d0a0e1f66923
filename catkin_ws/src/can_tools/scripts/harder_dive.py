#!/usr/bin/env python3
"""Harder copies of a benchmark dive, for robustness checks of the estimators.

  harder_dive.py acoustic SRC DST --seed N [--loss 0.3] [--multipath 0.08] [--bias-deg 3]
      drops packets, delays some by a late multipath arrival (15-80 m longer path) and adds a
      constant to the compass heading.
  harder_dive.py ship SRC DST --seed N --track circle|line|drift
      replaces the ship: a new track, its GPS (1.5 m noise) and every OWTT packet regenerated
      from the truth vehicle (3 % loss, 1 m range noise, 0.1 m/s range-rate noise, the ship's
      position in the packet with its GPS noise), on the dive's TDMA slots.

The copy keeps every other file. It reads truth.csv to make data, as a simulator does; the
estimators never read it. Standard library only.
"""
import argparse
import bisect
import csv
import json
import math
import os
import random
import shutil
import sys


def copy_dive(src, dst):
    if not os.path.isfile(os.path.join(src, 'meta.json')):
        sys.exit('harder_dive: no dive at %s (meta.json missing)' % src)
    os.makedirs(dst, exist_ok=True)
    for f in os.listdir(src):
        shutil.copy(os.path.join(src, f), dst)
    return json.load(open(os.path.join(src, 'meta.json')))


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def write(path, rows, fields):
    with open(path, 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)


def acoustic(a):
    rnd = random.Random(a.seed)
    meta = copy_dive(a.src, a.dst)
    c = meta['sound_speed_mps']
    rows = read(os.path.join(a.src, 'owtt.csv'))
    out, late = [], 0
    for r in rows:
        if rnd.random() < a.loss:
            continue
        if rnd.random() < a.multipath:
            extra = rnd.uniform(15.0, 80.0) / c
            r['travel_time_s'] = '%.6f' % (float(r['travel_time_s']) + extra)
            r['toa'] = '%.6f' % (float(r['toa']) + extra)
            late += 1
        out.append(r)
    write(os.path.join(a.dst, 'owtt.csv'), out, list(rows[0].keys()))
    ahrs = read(os.path.join(a.src, 'vehicle_ahrs.csv'))
    for r in ahrs:
        r['heading_deg'] = '%.4f' % ((float(r['heading_deg']) + a.bias_deg) % 360.0)
    write(os.path.join(a.dst, 'vehicle_ahrs.csv'), ahrs, list(ahrs[0].keys()))
    meta['packets']['received'] = len(out)
    meta['packets']['multipath_outliers'] = late
    meta['harder'] = {'kind': 'acoustic', 'seed': a.seed, 'loss': a.loss,
                      'multipath': a.multipath, 'extra_heading_bias_deg': a.bias_deg}
    json.dump(meta, open(os.path.join(a.dst, 'meta.json'), 'w'), indent=2)
    print('%s: %d of %d packets kept, %d late' % (a.dst, len(out), len(rows), late))


def ship(a):
    rnd = random.Random(a.seed)
    meta = copy_dive(a.src, a.dst)
    c = meta['sound_speed_mps']
    lat0, lon0 = meta['origin']['lat_deg'], meta['origin']['lon_deg']
    # WGS-84 metres per degree at the origin: the dives span a few hundred metres.
    e2, r_eq = 0.00669438, 6378137.0
    s2 = math.sin(math.radians(lat0)) ** 2
    m_lat = math.pi / 180.0 * r_eq * (1 - e2) / (1 - e2 * s2) ** 1.5
    m_lon = math.pi / 180.0 * r_eq * math.cos(math.radians(lat0)) / math.sqrt(1 - e2 * s2)
    truth = read(os.path.join(a.src, 'truth.csv'))
    tt = [float(x['t']) for x in truth]

    def vehicle(t):
        i = min(max(bisect.bisect_left(tt, t), 1), len(tt) - 1)
        p, q = truth[i - 1], truth[i]
        f = (t - tt[i - 1]) / (tt[i] - tt[i - 1])
        return [float(p[k]) + f * (float(q[k]) - float(p[k])) for k in ('north_m', 'east_m', 'depth_m')]

    cn = sum(float(x['north_m']) for x in truth) / len(truth)
    ce = sum(float(x['east_m']) for x in truth) / len(truth)

    def ship_at(t):
        s = t - tt[0]
        if a.track == 'circle':  # a 180 m circle round the survey, 15 min a turn (1.3 m/s)
            w = 2.0 * math.pi / 900.0
            return cn + 180.0 * math.cos(w * s + a.seed), ce + 180.0 * math.sin(w * s + a.seed)
        if a.track == 'line':  # back and forth at 1 m/s along a 400 m line beside the survey
            p = s % 800.0
            p = p if p < 400.0 else 800.0 - p
            return cn - 200.0 + 0.2 * p, ce - 250.0 + p
        # drift: holding station 250 m off the survey, drifting a few tens of metres
        return cn + 250.0 + 30.0 * math.sin(s / 300.0), ce + 40.0 * math.cos(s / 500.0)

    def geodetic(n, e):
        return lat0 + n / m_lat, lon0 + e / m_lon

    gps = read(os.path.join(a.src, 'ship_gps.csv'))
    for r in gps:
        n, e = ship_at(float(r['t']))
        la, lo = geodetic(n + rnd.gauss(0, 1.5), e + rnd.gauss(0, 1.5))
        r['lat_deg'], r['lon_deg'] = '%.8f' % la, '%.8f' % lo
    write(os.path.join(a.dst, 'ship_gps.csv'), gps, list(gps[0].keys()))
    orig = read(os.path.join(a.src, 'owtt.csv'))
    cycle = meta['tdma']['cycle_s']
    slots = meta['tdma']['ship_to_auv_can_slots_s']
    depth = meta.get('ship_transducer_depth_m', 1.0)
    rows = []
    start = math.ceil(tt[0] / cycle) * cycle
    k = 0
    while start + k * cycle < tt[-1] - cycle:
        for slot in slots:
            tol = start + k * cycle + slot
            if rnd.random() < 0.03:
                continue
            sn, se = ship_at(tol)
            tau = 0.0
            for _ in range(6):  # the vehicle moves while the sound travels
                v = vehicle(tol + tau)
                tau = math.dist(v, (sn, se, depth)) / c
            toa = tol + tau + rnd.gauss(0, 1.0 / c)
            # Doppler: the vehicle's velocity at TOA against the ship's at TOL, along the LOS.
            v0, v1 = vehicle(toa), vehicle(toa + 0.1)
            s1 = ship_at(tol + 0.1)
            los = [v0[0] - sn, v0[1] - se, v0[2] - depth]
            rel = [(v1[0] - v0[0] - (s1[0] - sn)) / 0.1, (v1[1] - v0[1] - (s1[1] - se)) / 0.1,
                   (v1[2] - v0[2]) / 0.1]
            rr = sum(p * q for p, q in zip(los, rel)) / math.sqrt(sum(p * p for p in los))
            la, lo = geodetic(sn + rnd.gauss(0, 1.5), se + rnd.gauss(0, 1.5))
            rows.append({'toa': '%.6f' % toa, 'tol': '%.6f' % tol, 'src': orig[0]['src'],
                         'dest': orig[0]['dest'], 'travel_time_s': '%.6f' % (toa - tol),
                         'ship_lat_deg': '%.8f' % la, 'ship_lon_deg': '%.8f' % lo,
                         'ship_depth_m': '%.2f' % depth,
                         'range_rate_mps': '%.4f' % (rr + rnd.gauss(0, 0.1))})
        k += 1
    write(os.path.join(a.dst, 'owtt.csv'), rows, list(orig[0].keys()))
    meta['packets'] = {'sent': len(rows), 'received': len(rows), 'multipath_outliers': 0}
    meta['harder'] = {'kind': 'ship', 'seed': a.seed, 'track': a.track}
    json.dump(meta, open(os.path.join(a.dst, 'meta.json'), 'w'), indent=2)
    print('%s: ship track %s, %d packets' % (a.dst, a.track, len(rows)))


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = p.add_subparsers(dest='kind', required=True)
    q = sub.add_parser('acoustic')
    q.add_argument('src'), q.add_argument('dst')
    q.add_argument('--seed', type=int, required=True)
    q.add_argument('--loss', type=float, default=0.3)
    q.add_argument('--multipath', type=float, default=0.08)
    q.add_argument('--bias-deg', type=float, default=3.0)
    q.set_defaults(run=acoustic)
    s = sub.add_parser('ship')
    s.add_argument('src'), s.add_argument('dst')
    s.add_argument('--seed', type=int, required=True)
    s.add_argument('--track', choices=['circle', 'line', 'drift'], required=True)
    s.set_defaults(run=ship)
    a = p.parse_args()
    a.run(a)


if __name__ == '__main__':
    main()
