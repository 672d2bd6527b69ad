#!/usr/bin/python3
"""How the velocity error depends on a FIXED radar time offset or mounting yaw (no online
calibration): the tolerance an online estimate must meet, to compare with its σ.

Each point runs roamer_offline on a copy of the dataset's radar log with every beam's stamp moved
earlier by Δt (a beam stamped t − Δt was taken at t − δt_true, so the smoother sees the offset
δt_true − Δt: the same as evaluating the beam at stamp − Δt, i.e. a held offset of Δt) or its
azimuth turned by Δψ (the beam direction in the radar frame Rz(Δψ) u(az) = u(az + Δψ): the same
as a held mounting correction δφ_z = Δψ), then roamer_eval. The beam's elevation and speed are
untouched, so the log stays the pipeline's output otherwise.

  radar_calibration_sensitivity.py --build B --dataset D --out O [--mode RI]
      [--offsets-ms -2,-1,0,1,2] [--yaws-deg 0,0.1,0.5] [--with-yaw-deg Y] [--with-offset-ms X]
      [--config-dir C]
(--with-yaw-deg: the yaw held during the offset points; --with-offset-ms: the offset held during
the yaw points.)
Prints one line per point: the fixed value and the velocity RMSE forward / lateral / vertical.
"""
import argparse
import json
import math
import os
import subprocess
import sys


def shifted_log(src, dst, dt_s, dyaw_rad):
    shift_ns = int(round(dt_s * 1e9))
    with open(src) as f, open(dst, "w") as g:
        for line in f:
            p = line.split()
            if p and p[0] == "R":
                if len(p) != 12:
                    sys.exit("%s: R line with %d fields" % (src, len(p)))
                p[1] = str(int(p[1]) - shift_ns)
                p[3] = repr(float(p[3]) + dyaw_rad)
                line = " ".join(p) + "\n"
            g.write(line)


def run_point(a, name, dt_s, dyaw_rad):
    out = os.path.join(a.out, name)
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, "radar_velocity.log")
    shifted_log(os.path.join(a.dataset, "radar_velocity.log"), log, dt_s, dyaw_rad)
    cmd = [os.path.join(a.build, "tools/offline/roamer_offline"), "--dataset", a.dataset, "--radar-log", log,
           "--mode", a.mode, "--out", out, "--quiet"]
    if a.config_dir:
        cmd += ["--config-dir", a.config_dir]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode:
        sys.exit("FAILED: %s\n%s%s" % (" ".join(cmd), r.stdout, r.stderr))
    js = os.path.join(out, "metrics.json")
    r = subprocess.run([os.path.join(a.build, "tools/eval/roamer_eval"), "--truth", os.path.join(a.dataset, "truth.tum"),
                        "--truth-vel", os.path.join(a.dataset, "truth_velocity.csv"), "--est",
                        os.path.join(out, "trajectory.tum"), "--est-vel", os.path.join(out, "velocity.csv"), "--json", js],
                       capture_output=True, text=True)
    if r.returncode:
        sys.exit("FAILED: roamer_eval %s\n%s%s" % (out, r.stdout, r.stderr))
    with open(js) as f:
        m = json.load(f)
    return m["vel_fwd_rmse_mps"], m["vel_lat_rmse_mps"], m["vel_vert_rmse_mps"]


def floats(s):
    return [float(x) for x in s.split(",") if x.strip()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--dataset", required=True, help="with radar_velocity.log")
    ap.add_argument("--out", required=True)
    ap.add_argument("--mode", default="RI")
    ap.add_argument("--config-dir", default="")
    ap.add_argument("--offsets-ms", default="", help="held radar time offsets to try [ms]")
    ap.add_argument("--yaws-deg", default="", help="held mounting yaw corrections to try [deg]")
    ap.add_argument("--with-yaw-deg", type=float, default=0.0, help="yaw held during the offset points [deg]")
    ap.add_argument("--with-offset-ms", type=float, default=0.0, help="offset held during the yaw points [ms]")
    a = ap.parse_args()
    for ms in floats(a.offsets_ms):
        f, l, v = run_point(a, "offset_%+.2fms" % ms, ms * 1e-3, math.radians(a.with_yaw_deg))
        print("offset %+6.2f ms (yaw %+.2f deg): vel RMSE fwd %.3f lat %.3f vert %.3f m/s" % (
            ms, a.with_yaw_deg, f, l, v))
    for deg in floats(a.yaws_deg):
        f, l, v = run_point(a, "yaw_%+.2fdeg" % deg, a.with_offset_ms * 1e-3, math.radians(deg))
        print("yaw %+5.2f deg (offset %+.2f ms): vel RMSE fwd %.3f lat %.3f vert %.3f m/s" % (
            deg, a.with_offset_ms, f, l, v))


if __name__ == "__main__":
    main()
