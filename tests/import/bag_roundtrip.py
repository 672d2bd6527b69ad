#!/usr/bin/env python3
"""Bag round trip: a simulated drive exported as a ROS 1 bag and as a ROS 2 MCAP bag, imported
back, and run offline in RI and LRI (radial-speed factor, point-cloud radar) must give the same
figures as the native dataset, to the conversion's rounding (float32 radar points in PointCloud2,
6-decimal TUM positions).

usage: bag_roundtrip.py BIN_DIR SOURCE_DIR WORK_DIR
BIN_DIR holds roamer_sim, roamer_bag_export, roamer_import, roamer_offline, roamer_eval.
"""
import json
import os
import shutil
import subprocess
import sys

BIN, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
# Bounds: the measured differences are at most 7.3e-6 m (APE rmse, RI) and 1e-6 elsewhere; the
# bounds leave room for a RANSAC inlier set flipping on a point that float32 rounding moves across
# the inlier threshold, which is a rounding effect too.
TOL = {"ape_trans_rmse_m": 1e-3, "ape_trans_max_m": 1e-3, "rpe10_trans_rmse_m": 1e-3,
       "rpe10_rot_rmse_deg": 1e-3, "vel_fwd_rmse_mps": 1e-4, "vel_lat_rmse_mps": 1e-4,
       "vel_vert_rmse_mps": 1e-4}


def run(*args):
    r = subprocess.run([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    if r.returncode != 0:
        sys.exit("FAILED: %s\n%s%s" % (" ".join(map(str, args)), r.stdout, r.stderr))
    return r.stdout


def figures(dataset, mode, name):
    out = os.path.join(WORK, "%s_%s" % (name, mode))
    run(os.path.join(BIN, "roamer_offline"), "--dataset", dataset, "--out", out, "--mode", mode,
        "--radar-source", "pointcloud", "--quiet")
    js = os.path.join(out, "eval.json")
    run(os.path.join(BIN, "roamer_eval"), "--truth", os.path.join(dataset, "truth.tum"),
        "--est", os.path.join(out, "trajectory.tum"), "--truth-vel", os.path.join(dataset, "truth_velocity.csv"),
        "--est-vel", os.path.join(out, "velocity.csv"), "--json", js)
    with open(js) as f:
        return json.load(f)


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    try:
        native = os.path.join(WORK, "native")
        run(os.path.join(BIN, "roamer_sim"), "--scenario", os.path.join(SRC, "tests/import/short_drive.yaml"),
            "--vehicle", os.path.join(SRC, "config/vehicle.yaml"), "--seed", "1", "--out", native)
        bags = {"ros1": ("bz2", "drive.bag"), "mcap": ("lz4", "drive.mcap")}
        imported = {}
        for fmt, (comp, fname) in bags.items():
            path = os.path.join(WORK, fname)
            run(os.path.join(BIN, "roamer_bag_export"), "--dataset", native, "--out", path, "--format", fmt,
                "--compression", comp)
            imported[fmt] = os.path.join(WORK, "imported_" + fmt)
            summary = json.loads(run(os.path.join(BIN, "roamer_import"), "--bag", path, "--map",
                                     os.path.join(SRC, "config/import/roamer_sim.yaml"), "--out", imported[fmt], "--quiet"))
            assert summary["radar_points_dropped_non_finite"] == 0 and summary["truth_twists_unmatched"] == 0, summary
        worst = {}
        for mode in ("RI", "LRI"):
            ref = figures(native, mode, "native")
            for fmt, ds in imported.items():
                got = figures(ds, mode, fmt)
                for key, tol in TOL.items():
                    d = abs(got[key] - ref[key])
                    worst[key] = max(worst.get(key, 0.0), d)
                    print("%-4s %-4s %-22s native %.6f imported %.6f |diff| %.2e" % (mode, fmt, key, ref[key], got[key], d))
                    if d > tol:
                        sys.exit("FAILED: %s %s %s differs by %.3g (bound %.3g)" % (mode, fmt, key, d, tol))
        print("worst differences: " + ", ".join("%s %.2e" % kv for kv in sorted(worst.items())))
    finally:
        shutil.rmtree(WORK, ignore_errors=True)


if __name__ == "__main__":
    main()
