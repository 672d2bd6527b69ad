#!/usr/bin/python3
"""When do a radar log's beams see the vehicle's velocity? The measured radial speeds against the truth.

Each valid beam of D/radar_velocity.log is compared with the truth's radial speed along the beam
centre, v_d = −uᵀ v_R, v_R = R_imu_radarᵀ (v_I + ω × p_imu_radar) at the instant the beam was taken
on the drive's clock (stamp − δt_true, δt_true and the mounting yaw from the manifest's
calibration_truth; the truth files are on the drive's clock, so the IMU's latency plays no part).
A beam that saw the state s seconds after that instant has the residual r = meas − v_d(t) ≈ s · v̇_d,
so the time shift is a least-squares fit of r on v̇_d. The fit is split by where v̇_d comes from:
  - the body velocity's change, per radar axis (−u_x·a_x, −u_y·a_y, −u_z·a_z; a = R_imu_radarᵀ v̇_I),
  - the lever arm's change, −uᵀ R_imu_radarᵀ (ω̇ × p_imu_radar) (pitch and roll accelerations),
plus a constant; residuals above --trim (outliers: other Doppler bins won) are left out. A stamp
error shifts every part alike; an error of the measurement tied to the motion shows in some parts
only. σ of each shift is the fit's, with the residuals' RMS as the noise (independent beams).
--pitch-window-s adds the pitch and roll deviations from their centred moving mean times the
forward speed as regressors (how the ground sits in the beam's footprint moves with them).

--write-dataset DIR writes a copy of D (symlinks, and a new radar_velocity.log) whose radial
speeds are
  --kind oracle:    the truth at the instant taken, plus the measured residual of another valid
                    beam (a fixed-seed permutation): the same noise, no tie to the motion;
  --kind corrected: the measurement minus the fitted lever-arm part (s_rot · v̇_d,rot),
  --kind corrected_pitch: minus the lever-arm and pitch/roll parts of the fit with the deviations,
for radar_calibration_sensitivity.py (which held offset suits the smoother on such beams).

  radar_beam_timing.py --dataset D [--trim 0.3] [--min-votes 0] [--pitch-window-s 1.0]
                       [--write-dataset DIR --kind oracle|corrected|corrected_pitch]
"""
import argparse
import bisect
import csv
import math
import os
import random
import re


def read_vehicle_radar(path):
    """translation_m and rotation_rpy_deg of extrinsics.T_imu_radar (the only keys needed)."""
    text = open(path).read()
    block = text[text.index("T_imu_radar:"):]
    def vec(key):
        m = re.search(key + r":\s*\[([^\]]*)\]", block)
        return [float(x) for x in m.group(1).split(",")]
    return vec("translation_m"), vec("rotation_rpy_deg")


def read_calibration_truth(path):
    truth = {}
    text = open(path).read()
    if "calibration_truth:" in text:
        for line in text[text.index("calibration_truth:"):].splitlines()[1:]:
            m = re.match(r"\s+(\w+):\s*([-+0-9.eE]+)", line)
            if not m:
                break
            truth[m.group(1)] = float(m.group(2))
    return truth


def rot_rpy(r, p, y):
    """Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def solve(A, b):
    """Gauss-Jordan with partial pivoting (small normal equations)."""
    n = len(b)
    M = [A[i][:] + [b[i]] for i in range(n)]
    for i in range(n):
        piv = max(range(i, n), key=lambda r: abs(M[r][i]))
        M[i], M[piv] = M[piv], M[i]
        for r in range(n):
            if r != i:
                f = M[r][i] / M[i][i]
                M[r] = [M[r][k] - f * M[i][k] for k in range(n + 1)]
    return [M[i][n] / M[i][i] for i in range(n)]


def fit(rows, cols):
    """Least squares of r on the columns; returns coefficients, their σ and the residual RMS."""
    A = [[sum(x[i] * x[j] for x, _ in rows) for j in cols] for i in cols]
    b = [sum(x[i] * r for x, r in rows) for i in cols]
    c = solve(A, b)
    res = [r - sum(c[k] * x[j] for k, j in enumerate(cols)) for x, r in rows]
    rms = math.sqrt(sum(e * e for e in res) / len(res))
    sig = [rms * math.sqrt(solve(A, [1.0 if k == i else 0.0 for k in range(len(cols))])[i]) for i in range(len(cols))]
    return c, sig, rms


class Truth:
    def __init__(self, d):
        tv = list(csv.DictReader(open(os.path.join(d, "truth_velocity.csv"))))
        self.t = [float(r["t_s"]) for r in tv]
        self.v = [(float(r["vx_body"]), float(r["vy_body"]), float(r["vz_body"])) for r in tv]
        self.w = [(float(r["wx_body"]), float(r["wy_body"]), float(r["wz_body"])) for r in tv]
        self.pitch, self.roll = [], []
        for line in open(os.path.join(d, "truth.tum")):
            if line.startswith("#") or not line.strip():
                continue
            qx, qy, qz, qw = (float(x) for x in line.split()[4:8])
            self.pitch.append(math.asin(max(-1.0, min(1.0, 2 * (qw * qy - qz * qx)))))
            self.roll.append(math.atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy)))

    def at(self, series, t):
        i = max(0, min(bisect.bisect_right(self.t, t) - 1, len(self.t) - 2))
        u = (t - self.t[i]) / (self.t[i + 1] - self.t[i])
        a, b = series[i], series[i + 1]
        if isinstance(a, tuple):
            return [a[j] * (1 - u) + b[j] * u for j in range(3)]
        return a * (1 - u) + b * u


def deviation(series, window_s, period_s):
    """series minus its centred moving mean over window_s."""
    s = [0.0]
    for x in series:
        s.append(s[-1] + x)
    half = max(1, int(window_s / period_s / 2))
    out = []
    for i in range(len(series)):
        a, b = max(0, i - half), min(len(series), i + half + 1)
        out.append(series[i] - (s[b] - s[a]) / (b - a))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dataset", required=True, help="with radar_velocity.log")
    ap.add_argument("--trim", type=float, default=0.3, help="leave out residuals above this [m/s]")
    ap.add_argument("--min-votes", type=int, default=0, help="fit only beams with at least this many voting pixels")
    ap.add_argument("--pitch-window-s", type=float, default=1.0, help="moving-mean window of the pitch/roll deviation [s]")
    ap.add_argument("--write-dataset", default="", help="write a copy of the dataset with new radial speeds here")
    ap.add_argument("--kind", choices=["oracle", "corrected", "corrected_pitch"], default="oracle")
    a = ap.parse_args()

    p, rpy = read_vehicle_radar(os.path.join(a.dataset, "vehicle.yaml"))
    cal = read_calibration_truth(os.path.join(a.dataset, "manifest.yaml"))
    R = matmul(rot_rpy(*(math.radians(x) for x in rpy)),
               rot_rpy(math.radians(cal.get("radar_roll_deg", 0.0)), math.radians(cal.get("radar_pitch_deg", 0.0)),
                       math.radians(cal.get("radar_yaw_deg", 0.0))))
    off_s, drift = cal.get("radar_time_offset_s", 0.0), cal.get("radar_time_drift_s_per_s", 0.0)
    tr = Truth(a.dataset)
    t_start = tr.t[0]
    h = 1e-3

    def to_radar(x):
        return [sum(R[k][j] * x[k] for k in range(3)) for j in range(3)]

    def v_radar(t):
        return to_radar([v + c for v, c in zip(tr.at(tr.v, t), cross(tr.at(tr.w, t), p))])

    def bearing(az, el):
        return (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))

    lines = [line.split() for line in open(os.path.join(a.dataset, "radar_velocity.log"))]
    beams = []  # (line index, instant taken, u, residual, regressors)
    pitch_dev = deviation(tr.pitch, a.pitch_window_s, tr.t[1] - tr.t[0])
    roll_dev = deviation(tr.roll, a.pitch_window_s, tr.t[1] - tr.t[0])
    for i, f in enumerate(lines):
        if not f or f[0] != "R" or len(f) != 12 or f[10] != "1":
            continue
        stamp_s = int(f[1]) * 1e-9
        t = stamp_s - (off_s + drift * (stamp_s - t_start))
        if t - t_start < 1.0 or t + h > tr.t[-1]:
            continue
        az, el = float(f[3]), float(f[4])
        u = bearing(az, el)
        r = float(f[5]) + sum(u[j] * v_radar(t)[j] for j in range(3))
        acc = to_radar([(x1 - x0) / (2 * h) for x0, x1 in zip(tr.at(tr.v, t - h), tr.at(tr.v, t + h))])
        wdot = [(x1 - x0) / (2 * h) for x0, x1 in zip(tr.at(tr.w, t - h), tr.at(tr.w, t + h))]
        lever = to_radar(cross(wdot, p))
        fwd = tr.at(tr.v, t)[0]
        x = [-u[0] * acc[0], -u[1] * acc[1], -u[2] * acc[2], -sum(u[j] * lever[j] for j in range(3)), 1.0,
             tr.at(pitch_dev, t) * fwd, tr.at(roll_dev, t) * fwd * math.sin(az)]
        beams.append((i, r, x))
    rows = [(x, r) for i, r, x in beams if abs(r) <= a.trim and int(lines[i][8]) >= a.min_votes]
    print("%d valid beams, %d with |residual| <= %.2f m/s and >= %d votes (calibration truth: offset %.1f ms, yaw %.2f deg)" % (
        len(beams), len(rows), a.trim, a.min_votes, off_s * 1e3, cal.get("radar_yaw_deg", 0.0)))
    c1, s1, rms1 = fit(rows, [0, 1, 2, 3, 4])
    one = [([x[0] + x[1] + x[2] + x[3], x[4]], r) for x, r in rows]
    c0, s0, _ = fit(one, [0, 1])
    print("one shift for all of v_d:      %+.2f ± %.2f ms (residual RMS %.4f m/s)" % (c0[0] * 1e3, s0[0] * 1e3, rms1))
    print("split: body velocity x %+.2f ± %.2f, y %+.2f ± %.2f, z %+.2f ± %.2f ms; lever arm %+.2f ± %.2f ms; "
          "constant %+.4f m/s" % (c1[0] * 1e3, s1[0] * 1e3, c1[1] * 1e3, s1[1] * 1e3, c1[2] * 1e3, s1[2] * 1e3,
                                  c1[3] * 1e3, s1[3] * 1e3, c1[4]))
    c2, s2, rms2 = fit(rows, [0, 1, 2, 3, 4, 5, 6])
    print("with pitch/roll deviation x speed (%.1f s window): lever arm %+.2f ± %.2f ms, body x %+.2f ± %.2f ms, "
          "pitch %+.4f ± %.4f, roll %+.4f ± %.4f m/s per (rad m/s) (RMS %.5f -> %.5f)" % (
              a.pitch_window_s, c2[3] * 1e3, s2[3] * 1e3, c2[0] * 1e3, s2[0] * 1e3, c2[5], s2[5], c2[6], s2[6],
              rms1, rms2))

    if a.write_dataset:
        os.makedirs(a.write_dataset, exist_ok=True)
        for name in os.listdir(a.dataset):
            dst = os.path.join(a.write_dataset, name)
            if name != "radar_velocity.log" and not os.path.lexists(dst):
                os.symlink(os.path.abspath(os.path.join(a.dataset, name)), dst)
        residuals = [r for _, r, _ in beams]
        random.Random(7).shuffle(residuals)
        for k, (i, r, x) in enumerate(beams):
            f = lines[i]
            meas = float(f[5])
            if a.kind == "oracle":
                v = meas - r + residuals[k]
            elif a.kind == "corrected":
                v = meas - c1[3] * x[3]
            else:
                v = meas - c2[3] * x[3] - c2[5] * x[5] - c2[6] * x[6]
            f[5] = repr(v)
            f[6] = repr(-v / math.cos(float(f[3])))
        with open(os.path.join(a.write_dataset, "radar_velocity.log"), "w") as g:
            for f in lines:
                g.write(" ".join(f) + "\n")
        print("wrote %s (%s)" % (os.path.join(a.write_dataset, "radar_velocity.log"), a.kind))


if __name__ == "__main__":
    main()
