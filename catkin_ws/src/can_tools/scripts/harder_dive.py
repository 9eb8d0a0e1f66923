#!/usr/bin/env python3
"""Harder copies of a benchmark dive, for robustness checks of the estimators.

  harder_dive.py acoustic SRC DST --seed N [--loss 0.3] [--multipath 0.08] [--bias-deg 3]
      drops packets, delays some by a late multipath arrival (15-80 m longer path) and adds a
      constant to the compass heading.
  harder_dive.py ship SRC DST --seed N --track circle|line|drift
      replaces the ship: a new track, its GPS (1.5 m noise) and every OWTT packet regenerated
      from the truth vehicle (3 % loss, 1 m range noise, 0.1 m/s range-rate noise, the ship's
      position in the packet with its GPS noise), on the dive's TDMA slots.
  harder_dive.py current SRC DST --seed N --profile turning|tide [--from 0.05] [--to 0.25]
                 [--dir-deg 30] [--turn-deg 90] [--period-s 7200] [--minor 0.08]
      adds a time-varying, spatially uniform water current c(t) (north, east; m/s) to the dive,
      on top of the one it has:
        turning: the speed grows linearly from --from to --to and the direction (toward, deg
                 from north) turns from --dir-deg by --turn-deg, over the dive;
        tide:    a rotary tidal current, an ellipse of semi-axes --to (along --dir-deg) and
                 --minor, turning once per --period-s (7200 s: about 90 deg and 0.1 m/s of
                 change in half an hour); --seed sets its phase.
      By kinematic superposition: a uniform current carries the vehicle and the water alike, so
      the water-relative motion is the same (the small force on the vehicle from the water's
      own acceleration, below 1e-3 m/s^2 here, is neglected), and so are the commands, fins,
      propeller, attitude, depth and the velocity through the water (vehicle_actuators,
      vehicle_ahrs and vehicle_depth are kept). What moves:
        truth.csv: north/east (and lat/lon) by the integral of c(t) from the start; current_n/e
                   by c(t); u, v, w over ground by c(t) rotated into the body frame;
        vehicle_dvl.csv: over ground, so by the same body-frame c(t) (at the true attitude);
        vehicle_gps.csv: each fix by the displacement at its time (the same noise draw);
        vehicle_dr.csv: the vehicle's DR integrates the DVL, so it moves by the displacement;
        owtt.csv: each packet keeps its launch time, its encoded ship position, its noise and
                  its fate (lost, late multipath), and its travel time and range rate change by
                  what the moved vehicle changes: the range at arrival from the encoded ship
                  position; the relative velocity along the (turned) line of sight, with the
                  ship's velocity from a +-15 s fit of its GPS; toa follows.
      ship_gps.csv is unchanged. --seed only sets the tide's phase: the copy is deterministic.
  harder_dive.py soundspeed SRC DST --percent P [--profile right|none]
      tells the estimator a sound speed P % off the water's: meta.json's sound_speed_mps becomes
      (1 + P/100) times the water's (the travel times are the water's, so every range the
      estimator computes is P % long). --profile right also writes sound_speed_profile.csv
      with the water's true speed (the dives' water is uniform), as a CTD cast would give it.
  harder_dive.py clock SRC DST --seed N [--wrong-second 0.03] [--offset-ms 0]
      clock faults of the vehicle's modem: on a share --wrong-second of the packets the TOA's
      whole second is one off (+1 s, or -1 s when that keeps toa > tol: toa and
      travel_time_s both move, as a TOA second read from a wrong host clock does); and a
      constant ship-to-vehicle clock offset --offset-ms added to every travel time (a range
      bias of offset x c). The ids of the wrong-second packets go into meta.json.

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
    m_lat, m_lon = metres_per_degree(lat0)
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


def metres_per_degree(lat0):
    """WGS-84 metres per degree of latitude and of longitude at lat0 (the dives span a few
    hundred metres)."""
    e2, r_eq = 0.00669438, 6378137.0
    s2 = math.sin(math.radians(lat0)) ** 2
    m_lat = math.pi / 180.0 * r_eq * (1 - e2) / (1 - e2 * s2) ** 1.5
    m_lon = math.pi / 180.0 * r_eq * math.cos(math.radians(lat0)) / math.sqrt(1 - e2 * s2)
    return m_lat, m_lon


def interp(ts, ys, t):
    i = min(max(bisect.bisect_left(ts, t), 1), len(ts) - 1)
    f = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
    f = min(max(f, 0.0), 1.0)
    return ys[i - 1] + f * (ys[i] - ys[i - 1])


def world_to_body(roll_deg, pitch_deg, yaw_deg, n, e):
    """R(roll, pitch, yaw)^T [n, e, 0]: a horizontal NED vector in body FRD (ZYX Euler)."""
    r, p, y = math.radians(roll_deg), math.radians(pitch_deg), math.radians(yaw_deg)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return (cy * cp * n + sy * cp * e,
            (cy * sp * sr - sy * cr) * n + (sy * sp * sr + cy * cr) * e,
            (cy * sp * cr + sy * sr) * n + (sy * sp * cr - cy * sr) * e)


def current(a):
    meta = copy_dive(a.src, a.dst)
    c_sound = meta['sound_speed_mps']
    lat0 = meta['origin']['lat_deg']
    m_lat, m_lon = metres_per_degree(lat0)
    truth = read(os.path.join(a.src, 'truth.csv'))
    tt = [float(x['t']) for x in truth]
    t0, t1 = tt[0], tt[-1]
    phase = random.Random(a.seed).uniform(0.0, 2.0 * math.pi)

    def added(t):
        f = min(max((t - t0) / (t1 - t0), 0.0), 1.0)
        if a.profile == 'turning':
            speed = a.from_mps + f * (a.to_mps - a.from_mps)
            d = math.radians(a.dir_deg + f * a.turn_deg)
            return speed * math.cos(d), speed * math.sin(d)
        w = 2.0 * math.pi * (t - t0) / a.period_s + phase
        along, across = a.to_mps * math.cos(w), a.minor * math.sin(w)
        d = math.radians(a.dir_deg)
        return (along * math.cos(d) - across * math.sin(d),
                along * math.sin(d) + across * math.cos(d))

    # The displacement is the integral of c(t) from the start (trapezoid on truth's 10 Hz).
    cur = [added(t) for t in tt]
    dn, de = [0.0], [0.0]
    for i in range(1, len(tt)):
        h = tt[i] - tt[i - 1]
        dn.append(dn[-1] + 0.5 * h * (cur[i - 1][0] + cur[i][0]))
        de.append(de[-1] + 0.5 * h * (cur[i - 1][1] + cur[i][1]))
    att = {k: [float(x[k]) for x in truth] for k in ('roll_deg', 'pitch_deg', 'yaw_deg')}

    def shift(t):
        return interp(tt, dn, t), interp(tt, de, t)

    def body_current(t):
        cn, ce = added(t)
        # yaw interpolated on the circle
        i = min(max(bisect.bisect_left(tt, t), 1), len(tt) - 1)
        ya, yb = att['yaw_deg'][i - 1], att['yaw_deg'][i]
        f = min(max((t - tt[i - 1]) / (tt[i] - tt[i - 1]), 0.0), 1.0)
        yaw0 = ya + f * (((yb - ya + 180.0) % 360.0) - 180.0)
        return world_to_body(interp(tt, att['roll_deg'], t), interp(tt, att['pitch_deg'], t),
                             yaw0, cn, ce)

    vehicle_n = [float(x['north_m']) + dn[i] for i, x in enumerate(truth)]
    vehicle_e = [float(x['east_m']) + de[i] for i, x in enumerate(truth)]
    vehicle_d = [float(x['depth_m']) for x in truth]
    for i, r in enumerate(truth):
        cb = world_to_body(att['roll_deg'][i], att['pitch_deg'][i], att['yaw_deg'][i], *cur[i])
        r['north_m'], r['east_m'] = '%.6f' % vehicle_n[i], '%.6f' % vehicle_e[i]
        r['lat_deg'] = '%.9f' % (float(r['lat_deg']) + dn[i] / m_lat)
        r['lon_deg'] = '%.9f' % (float(r['lon_deg']) + de[i] / m_lon)
        for k, col in enumerate(('u_mps', 'v_mps', 'w_mps')):
            r[col] = '%.6f' % (float(r[col]) + cb[k])
        r['current_n_mps'] = '%.6f' % (float(r['current_n_mps']) + cur[i][0])
        r['current_e_mps'] = '%.6f' % (float(r['current_e_mps']) + cur[i][1])
    write(os.path.join(a.dst, 'truth.csv'), truth, list(truth[0].keys()))

    dvl_path = os.path.join(a.src, 'vehicle_dvl.csv')
    if os.path.isfile(dvl_path):
        dvl = read(dvl_path)
        for r in dvl:
            cb = body_current(float(r['t']))
            for k, col in enumerate(('u_mps', 'v_mps', 'w_mps')):
                r[col] = '%.6f' % (float(r[col]) + cb[k])
        write(os.path.join(a.dst, 'vehicle_dvl.csv'), dvl, list(dvl[0].keys()))
    for name in ('vehicle_gps.csv', 'vehicle_dr.csv'):
        path = os.path.join(a.src, name)
        if not os.path.isfile(path):
            continue
        rows = read(path)
        for r in rows:
            sn, se = shift(float(r['t']))
            r['lat_deg'] = '%.9f' % (float(r['lat_deg']) + sn / m_lat)
            r['lon_deg'] = '%.9f' % (float(r['lon_deg']) + se / m_lon)
        write(os.path.join(a.dst, name), rows, list(rows[0].keys()))

    orig_n = [v - d for v, d in zip(vehicle_n, dn)]
    orig_e = [v - d for v, d in zip(vehicle_e, de)]
    lon0 = meta['origin']['lon_deg']

    def velocity(ts, ys, t, h=0.1):
        return (interp(ts, ys, t + h) - interp(ts, ys, t - h)) / (2.0 * h)

    # The ship's velocity enters the range rate through the line of sight, which the moved
    # vehicle turns: a least-squares slope of its GPS over +-15 s (1.5 m noise at 1 Hz: about
    # 0.03 m/s), zero when too few fixes.
    ship_fix = read(os.path.join(a.src, 'ship_gps.csv'))
    st = [float(r['t']) for r in ship_fix]
    sn_all = [(float(r['lat_deg']) - lat0) * m_lat for r in ship_fix]
    se_all = [(float(r['lon_deg']) - lon0) * m_lon for r in ship_fix]

    def ship_velocity(t, half=15.0):
        i0, i1 = bisect.bisect_left(st, t - half), bisect.bisect_right(st, t + half)
        if i1 - i0 < 3:
            return 0.0, 0.0
        tm = sum(st[i0:i1]) / (i1 - i0)
        stt = sum((x - tm) ** 2 for x in st[i0:i1])
        if stt <= 0.0:
            return 0.0, 0.0
        return tuple(sum((st[i] - tm) * ys[i] for i in range(i0, i1)) / stt for ys in (sn_all, se_all))

    owtt = read(os.path.join(a.src, 'owtt.csv'))
    for r in owtt:
        tol, tau = float(r['tol']), float(r['travel_time_s'])
        sn = (float(r['ship_lat_deg']) - lat0) * m_lat
        se = (float(r['ship_lon_deg']) - lon0) * m_lon
        sd = float(r['ship_depth_m'])
        toa = tol + tau
        old = (interp(tt, orig_n, toa), interp(tt, orig_e, toa), interp(tt, vehicle_d, toa))
        r_old = math.dist(old, (sn, se, sd))
        new_tau = tau
        for _ in range(4):  # the vehicle moves while the sound travels
            t_arr = tol + new_tau
            new = (interp(tt, vehicle_n, t_arr), interp(tt, vehicle_e, t_arr),
                   interp(tt, vehicle_d, t_arr))
            new_tau = tau + (math.dist(new, (sn, se, sd)) - r_old) / c_sound
        # Range rate: the relative velocity along the line of sight, before and after; the
        # difference keeps the packet's own noise draw.
        t_arr = tol + new_tau
        v_old = (velocity(tt, orig_n, toa), velocity(tt, orig_e, toa), velocity(tt, vehicle_d, toa))
        cn, ce = added(t_arr)
        v_new = (velocity(tt, orig_n, t_arr) + cn, velocity(tt, orig_e, t_arr) + ce,
                 velocity(tt, vehicle_d, t_arr))
        vs = ship_velocity(tol) + (0.0,)
        los_old = [old[k] - (sn, se, sd)[k] for k in range(3)]
        los_new = [new[k] - (sn, se, sd)[k] for k in range(3)]
        n_old = math.sqrt(sum(x * x for x in los_old))
        n_new = math.sqrt(sum(x * x for x in los_new))
        rr = (float(r['range_rate_mps'])
              + sum(los_new[k] * (v_new[k] - vs[k]) for k in range(3)) / n_new
              - sum(los_old[k] * (v_old[k] - vs[k]) for k in range(3)) / n_old)
        r['travel_time_s'] = '%.6f' % new_tau
        r['toa'] = '%.6f' % (tol + new_tau)
        r['range_rate_mps'] = '%.4f' % rr
    write(os.path.join(a.dst, 'owtt.csv'), owtt, list(owtt[0].keys()))
    c_end = added(t1)
    meta['harder'] = {'kind': 'current', 'seed': a.seed, 'profile': a.profile,
                      'from_mps': a.from_mps, 'to_mps': a.to_mps, 'dir_deg': a.dir_deg,
                      'turn_deg': a.turn_deg, 'period_s': a.period_s, 'minor_mps': a.minor,
                      'added_current_start_ne_mps': [round(x, 4) for x in cur[0]],
                      'added_current_end_ne_mps': [round(x, 4) for x in c_end],
                      'displacement_end_ne_m': [round(dn[-1], 2), round(de[-1], 2)]}
    json.dump(meta, open(os.path.join(a.dst, 'meta.json'), 'w'), indent=2)
    print('%s: current %s, added (%.3f, %.3f) -> (%.3f, %.3f) m/s, carried %.0f m' %
          (a.dst, a.profile, cur[0][0], cur[0][1], c_end[0], c_end[1], math.hypot(dn[-1], de[-1])))


def soundspeed(a):
    meta = copy_dive(a.src, a.dst)
    water = meta['sound_speed_mps']
    meta['sound_speed_mps'] = round(water * (1.0 + a.percent / 100.0), 4)
    profile = os.path.join(a.dst, 'sound_speed_profile.csv')
    if os.path.exists(profile):
        os.remove(profile)
    if a.profile == 'right':
        # Uniform water: the same speed from the surface to below the deepest point of the dive.
        write(profile, [{'depth_m': 0.0, 'sound_speed_mps': water},
                        {'depth_m': 100.0, 'sound_speed_mps': water}],
              ['depth_m', 'sound_speed_mps'])
    meta['harder'] = {'kind': 'soundspeed', 'percent': a.percent, 'water_sound_speed_mps': water,
                      'profile': a.profile}
    json.dump(meta, open(os.path.join(a.dst, 'meta.json'), 'w'), indent=2)
    print('%s: sound_speed_mps %.2f for water of %.2f (%+.2f %%), profile %s' %
          (a.dst, meta['sound_speed_mps'], water, a.percent, a.profile))


def clock(a):
    rnd = random.Random(a.seed)
    meta = copy_dive(a.src, a.dst)
    rows = read(os.path.join(a.src, 'owtt.csv'))
    fields = list(rows[0].keys())
    wrong = []
    for i, r in enumerate(rows):
        tt = float(r['travel_time_s']) + a.offset_ms / 1000.0
        toa = float(r['tol']) + tt
        if rnd.random() < a.wrong_second:
            k = 1.0 if rnd.random() < 0.5 or tt < 1.0 else -1.0
            toa += k
            tt += k
            wrong.append(i)
        r['travel_time_s'] = '%.6f' % tt
        r['toa'] = '%.6f' % toa
    # toa is the file's time column: keep it sorted.
    order = sorted(range(len(rows)), key=lambda i: float(rows[i]['toa']))
    write(os.path.join(a.dst, 'owtt.csv'), [rows[i] for i in order], fields)
    meta['harder'] = {'kind': 'clock', 'seed': a.seed, 'wrong_second': a.wrong_second,
                      'offset_ms': a.offset_ms, 'wrong_second_rows': wrong}
    json.dump(meta, open(os.path.join(a.dst, 'meta.json'), 'w'), indent=2)
    print('%s: %d of %d packets with a wrong TOA second, offset %.3f ms' %
          (a.dst, len(wrong), len(rows), a.offset_ms))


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
    c = sub.add_parser('current')
    c.add_argument('src'), c.add_argument('dst')
    c.add_argument('--seed', type=int, required=True)
    c.add_argument('--profile', choices=['turning', 'tide'], required=True)
    c.add_argument('--from', dest='from_mps', type=float, default=0.05,
                   help='turning: speed at the start (m/s)')
    c.add_argument('--to', dest='to_mps', type=float, default=0.25,
                   help='turning: speed at the end; tide: major semi-axis (m/s)')
    c.add_argument('--dir-deg', type=float, default=30.0,
                   help='direction toward, at the start / of the major axis (deg from north)')
    c.add_argument('--turn-deg', type=float, default=90.0, help='turning: turn over the dive')
    c.add_argument('--period-s', type=float, default=7200.0, help='tide: period (s)')
    c.add_argument('--minor', type=float, default=0.08, help='tide: minor semi-axis (m/s)')
    c.set_defaults(run=current)
    v = sub.add_parser('soundspeed')
    v.add_argument('src'), v.add_argument('dst')
    v.add_argument('--percent', type=float, required=True,
                   help='the told sound speed minus the water\'s, in % of the water\'s')
    v.add_argument('--profile', choices=['none', 'right'], default='none')
    v.set_defaults(run=soundspeed)
    k = sub.add_parser('clock')
    k.add_argument('src'), k.add_argument('dst')
    k.add_argument('--seed', type=int, required=True)
    k.add_argument('--wrong-second', type=float, default=0.03,
                   help='share of packets whose TOA second is one off')
    k.add_argument('--offset-ms', type=float, default=0.0,
                   help='constant clock offset added to every travel time (ms)')
    k.set_defaults(run=clock)
    a = p.parse_args()
    a.run(a)


if __name__ == '__main__':
    main()
