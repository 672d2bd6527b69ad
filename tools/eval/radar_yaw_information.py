#!/usr/bin/python3
"""How much a drive tells about the radar's mounting yaw without LiDAR (RI): a lower bound on σ.

A mounting yaw error δφ rotates the radar's body velocity about z: v' = Rz(δφ) v. Every beam's
radial speed is then explained exactly by a body velocity v' (for a yaw about the radar's own z
and a near-level boresight), so the radar alone cannot see δφ: it shows only where the IMU says
how v' must evolve. With v̇ = f − ω × v (f the specific force, body frame),
  v̇' = Rz(δφ) f − ω × v'   (Rz(δφ) ω ≈ ω: the rates are mostly about z),
so the IMU's prediction of v' is off by (Rz(δφ) − I) f ≈ δφ (−f_y, f_x, 0): the horizontal
specific force (forward acceleration, the centripetal acceleration in turns, gravity on slopes)
is the only excitation. The smoother models the IMU's velocity increments as white with density
q = accel_noise_scale · accel_noise_density (smoother_params.h: the vehicle's vibration), so with
every other state known and the accelerometer bias an unknown constant (the drive mean of f is
removed), the information on δφ up to t is ∫ |f_h − f̄_h|² dt / q² and 1/√ of it is the smallest
σ_δφ a smoother can reach. In LRI the LiDAR's relative poses give v directly and the beams see δφ
through −sin(az)·v_fwd, which is why the yaw converges in seconds there.

f_h is the truth's: world velocity differenced over ±--dt s (the node scale, not the vibration),
rotated into the body frame with gravity added. Printed at a few times next to the run's σ and
estimate from calibration.csv.

  radar_yaw_information.py --dataset D --run O [--q 0.0235] [--dt 0.05]
"""
import argparse
import bisect
import csv
import math


def quat_to_R(qx, qy, qz, qw):
    return [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dataset", required=True, help="with truth.tum and truth_velocity.csv")
    ap.add_argument("--run", required=True, help="roamer_offline output with calibration.csv")
    ap.add_argument("--q", type=float, default=40.0 * 5.886e-4,
                    help="velocity noise density of the IMU increments [m/s/sqrt(s)] (default: 40 x the MTi's)")
    ap.add_argument("--dt", type=float, default=0.05, help="half-width of the velocity difference [s]")
    ap.add_argument("--gravity", type=float, default=9.80665)
    a = ap.parse_args()
    tv = list(csv.DictReader(open(a.dataset + "/truth_velocity.csv")))
    T = [float(r["t_s"]) for r in tv]
    Vw = [(float(r["vx_world"]), float(r["vy_world"]), float(r["vz_world"])) for r in tv]
    poses = [l.split() for l in open(a.dataset + "/truth.tum") if l.strip() and not l.startswith("#")]
    if len(poses) != len(tv):
        raise SystemExit("truth.tum and truth_velocity.csv differ in length")
    n = len(T)
    samples = []  # (t, f_x, f_y, dt)
    for i in range(1, n - 1):
        j0 = bisect.bisect_left(T, T[i] - a.dt)
        j1 = min(n - 1, bisect.bisect_left(T, T[i] + a.dt))
        if j1 <= j0:
            continue
        aw = [(Vw[j1][k] - Vw[j0][k]) / (T[j1] - T[j0]) for k in range(3)]
        aw[2] += a.gravity  # specific force = a − g_w, g_w = (0, 0, −g)
        R = quat_to_R(*[float(x) for x in poses[i][4:8]])
        fb = [sum(R[r][k] * aw[r] for r in range(3)) for k in range(3)]  # Rᵀ f_w
        samples.append((T[i], fb[0], fb[1], 0.5 * (T[i + 1] - T[i - 1])))
    mx = sum(s[1] * s[3] for s in samples) / sum(s[3] for s in samples)
    my = sum(s[2] * s[3] for s in samples) / sum(s[3] for s in samples)
    rows = list(csv.DictReader(open(a.run + "/calibration.csv")))
    t0 = float(rows[0]["t_s"])
    est = [(float(r["t_s"]) - t0, float(r["radar_rot_z_rad"]), float(r["radar_rot_z_sigma_rad"])) for r in rows]
    marks = [5, 10, 20, 30, 45, 60, 75, 90, 105, 117]
    info, k = 0.0, 0
    for t, fx, fy, dt in samples:
        info += ((fx - mx) ** 2 + (fy - my) ** 2) * dt / a.q ** 2
        while k < len(marks) and t - T[0] >= marks[k]:
            m = marks[k]
            _, yaw, sd = next((x for x in est if x[0] >= m - 0.1), est[-1])
            print("t %3d s: IMU-noise bound sigma %.3f deg; the run: sigma %.3f deg, estimate %.3f deg" % (
                m, math.degrees(1.0 / math.sqrt(info)) if info > 0 else float("inf"), math.degrees(sd),
                math.degrees(yaw)))
            k += 1


if __name__ == "__main__":
    main()
