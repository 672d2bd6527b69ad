#!/usr/bin/python3
"""How much a drive tells about the radar time offset: the beams' information on δt alone.

A beam stamped t sees the radar velocity at t − δt, so to first order its radial speed changes by
−δt · ê·v̇ (ê the beam direction, v̇ the body-frame velocity change: the factor's regressor,
radar_calibrated_velocity_factor.h). With the beam noise σ, the information on δt with every other
state known is Σ (ê·v̇)²/σ² over the beams; 1/√ of it is the smallest σ_δt a smoother can reach
(it is larger in the smoother, which also estimates the velocity, the biases and the mounting).
v̇ is the truth's body-velocity change over the 50 ms before the beam (the factor's IMU mean), ê
from the beam's azimuth and elevation with the boresight along body x (the mount's rotation is
ignored). Printed at a few times, next to the run's σ and estimate from calibration.csv.

  radar_offset_information.py --dataset D --run O [--sigma 0.1]
"""
import argparse
import bisect
import csv
import math


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dataset", required=True, help="with radar_velocity.log")
    ap.add_argument("--run", required=True, help="roamer_offline output with calibration.csv")
    ap.add_argument("--sigma", type=float, default=0.1, help="beam speed noise [m/s] (smoother.radar_sigma_mps)")
    a = ap.parse_args()
    tv = list(csv.DictReader(open(a.dataset + "/truth_velocity.csv")))
    T = [float(r["t_s"]) for r in tv]
    V = [(float(r["vx_body"]), float(r["vy_body"]), float(r["vz_body"])) for r in tv]

    def v_body(t):
        i = max(0, min(bisect.bisect_right(T, t) - 1, len(T) - 2))
        u = (t - T[i]) / (T[i + 1] - T[i])
        return [V[i][j] * (1 - u) + V[i + 1][j] * u for j in range(3)]

    rows = list(csv.DictReader(open(a.run + "/calibration.csv")))
    t0 = float(rows[0]["t_s"])
    est = [(float(r["t_s"]) - t0, float(r["radar_time_offset_s"]), float(r["radar_time_offset_sigma_s"])) for r in rows]
    marks = [10, 20, 30, 45, 60, 75, 90, 105, 118]
    info, at_mark = 0.0, {}
    for line in open(a.dataset + "/radar_velocity.log"):
        f = line.split()
        if not f or f[0] != "R":
            continue
        t = int(f[1]) * 1e-9
        if t - T[0] < 1.0:
            continue
        az, el = float(f[3]), float(f[4])
        e = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
        now, before = v_body(t), v_body(t - 0.05)
        v_dot = [(now[j] - before[j]) / 0.05 for j in range(3)]
        info += (sum(e[j] * v_dot[j] for j in range(3)) / a.sigma) ** 2
        for m in marks:
            if m not in at_mark and t - T[0] >= m:
                at_mark[m] = info
    for m in marks:
        if m not in at_mark:
            continue
        t, td, sd = next(x for x in est if x[0] >= m - 1.0)
        print("t %3d s: beams-only sigma %.1f ms; the run: sigma %.1f ms, estimate %.1f ms" % (
            m, 1e3 / math.sqrt(at_mark[m]), sd * 1e3, td * 1e3))


if __name__ == "__main__":
    main()
