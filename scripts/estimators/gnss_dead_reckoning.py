#!/usr/bin/python3
"""An example external estimator for `glio run --external`: GNSS fixes dead-reckoned with the IMU.

Usage: gnss_dead_reckoning.py KITTI_FOLDER OUT.tum

Reads gnss.csv and imu.csv of a KITTI-style folder (`glio record --format kitti`), projects the
float and fixed fixes to a local east-north-up plane around the first one, integrates the gyro's
z rate for the heading (started from the GNSS track once the robot has moved 1 m) and, between
fixes, moves on at the last GNSS speed along that heading. Writes one TUM pose per IMU sample
decimated to 10 Hz. Python 3 standard library only.
"""
import csv
import math
import sys

EARTH_RADIUS_M = 6378137.0
USABLE = {2, 3}  # float, fixed


def read_rows(path):
    with open(path, newline="") as f:
        return [[float(v) for v in row] for i, row in enumerate(csv.reader(f)) if i > 0 and row]


def enu_fixes(gnss):
    fixes = [r for r in gnss if int(r[4]) in USABLE]
    if not fixes:
        sys.exit("no float or fixed GNSS fix in gnss.csv")
    lat0, lon0 = math.radians(fixes[0][1]), math.radians(fixes[0][2])
    out = []
    for t, lat, lon, alt, *_ in fixes:
        e = (math.radians(lon) - lon0) * math.cos(lat0) * EARTH_RADIUS_M
        n = (math.radians(lat) - lat0) * EARTH_RADIUS_M
        out.append((t, e, n, alt - fixes[0][3]))
    return out


def initial_heading(fixes):
    t0, e0, n0, _ = fixes[0]
    for _, e, n, _ in fixes:
        if math.hypot(e - e0, n - n0) > 1.0:
            return math.atan2(n - n0, e - e0)
    return 0.0


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    folder, out_path = sys.argv[1], sys.argv[2]
    fixes = enu_fixes(read_rows(folder + "/gnss.csv"))
    imu = read_rows(folder + "/imu.csv")
    yaw = initial_heading(fixes)
    k = 0  # next fix to use
    pos = list(fixes[0][1:])
    vel = [0.0, 0.0, 0.0]
    last_t = imu[0][0]
    last_out = -1.0
    with open(out_path, "w") as out:
        for t, _ax, _ay, _az, _gx, _gy, gz in imu:
            dt = t - last_t
            last_t = t
            yaw += gz * dt
            speed = math.hypot(vel[0], vel[1])
            pos[0] += speed * math.cos(yaw) * dt
            pos[1] += speed * math.sin(yaw) * dt
            while k < len(fixes) and fixes[k][0] <= t:
                if k > 0:
                    span = fixes[k][0] - fixes[k - 1][0]
                    if 0.0 < span < 1.0:
                        vel = [(fixes[k][i] - fixes[k - 1][i]) / span for i in (1, 2, 3)]
                pos = list(fixes[k][1:])
                k += 1
            if t - last_out >= 0.1 - 1e-9:
                last_out = t
                qz, qw = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
                out.write(f"{t:.9f} {pos[0]:.6f} {pos[1]:.6f} {pos[2]:.6f} 0 0 {qz:.9f} {qw:.9f}\n")


if __name__ == "__main__":
    main()
