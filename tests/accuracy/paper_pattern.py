#!/usr/bin/python3
"""The paper's pattern on one fixed-seed simulated drive, through the offline runner:

  nominal:  LRI forward-velocity RMSE <= LI's + 0.02 m/s, and LRI RPE <= LI's + 10 %
  dropout:  Dropout-LRI keeps its velocity error (<= LRI's + 0.05 m/s) and nearly its RPE
            (<= 1.3 x LI's nominal RPE, as in the paper: 0.405 vs 0.342; measured here it is about
            2 x LRI's nominal, see README), while Dropout-LI is clearly worse (velocity RMSE >= 1.3 x LI's and
            >= Dropout-LRI's + 0.05 m/s; RPE >= 1.5 x Dropout-LRI's)
  3-D:      radial-speed factors keep lateral velocity bounded where forward-only drifts
            (RI-3D lateral RMSE < 0.7 x RI's)

The bounds are tolerances around the pattern, not fitted to one run: the measured figures are
printed and written to OUT/metrics.json.
"""
import argparse
import json
import os
import subprocess
import sys

RUNS = {
    "LI": ["--mode", "LI"],
    "LRI": ["--mode", "LRI", "--radar-factor", "forward"],
    "RI": ["--mode", "RI", "--radar-factor", "forward"],
    "RI-3D": ["--mode", "RI", "--radar-factor", "radial"],
    "Dropout-LI": ["--mode", "LI", "--dropout", "50", "80"],
    "Dropout-LRI": ["--mode", "LRI", "--radar-factor", "forward", "--dropout", "50", "80"],
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    os.makedirs(a.out, exist_ok=True)
    m = {}
    for name, args in RUNS.items():
        d = os.path.join(a.out, name)
        os.makedirs(d, exist_ok=True)
        cmd = [os.path.join(a.build, "tools/offline/roamer_offline"), "--dataset", a.dataset, "--out", d,
               "--radar-log", os.path.join(a.dataset, "radar_velocity.log"), "--config-dir",
               os.path.join(src, "config"), "--quiet"] + args
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode:
            print("FAILED: %s\n%s%s" % (" ".join(cmd), r.stdout, r.stderr))
            sys.exit(1)
        js = os.path.join(d, "metrics.json")
        r = subprocess.run([os.path.join(a.build, "tools/eval/roamer_eval"), "--truth", os.path.join(a.dataset, "truth.tum"),
                            "--truth-vel", os.path.join(a.dataset, "truth_velocity.csv"), "--est",
                            os.path.join(d, "trajectory.tum"), "--est-vel", os.path.join(d, "velocity.csv"), "--json", js, "--align", "se3"],
                           capture_output=True, text=True)
        if r.returncode:
            print("FAILED: roamer_eval %s\n%s%s" % (name, r.stdout, r.stderr))
            sys.exit(1)
        with open(js) as f:
            m[name] = json.load(f)
        print("%-12s vel_fwd_rmse %.3f m/s  vel_lat_rmse %.3f m/s  rpe10_full %.3f  rpe10_trans %.3f m  ape %.2f m" % (
            name, m[name]["vel_fwd_rmse_mps"], m[name]["vel_lat_rmse_mps"], m[name]["rpe10_full_rmse"],
            m[name]["rpe10_trans_rmse_m"], m[name]["ape_trans_rmse_m"]), flush=True)
    with open(os.path.join(a.out, "metrics.json"), "w") as f:
        json.dump(m, f, indent=2)
    v = {k: m[k]["vel_fwd_rmse_mps"] for k in m}
    rpe = {k: m[k]["rpe10_full_rmse"] for k in m}
    checks = [
        ("LRI vel <= LI vel + 0.02", v["LRI"] <= v["LI"] + 0.02),
        ("LRI rpe <= 1.1 x LI rpe", rpe["LRI"] <= 1.1 * rpe["LI"]),
        ("Dropout-LRI vel <= LRI vel + 0.05", v["Dropout-LRI"] <= v["LRI"] + 0.05),
        ("Dropout-LRI rpe <= 1.3 x LI rpe", rpe["Dropout-LRI"] <= 1.3 * rpe["LI"]),
        ("Dropout-LI vel >= 1.3 x LI vel", v["Dropout-LI"] >= 1.3 * v["LI"]),
        ("Dropout-LI vel >= Dropout-LRI vel + 0.05", v["Dropout-LI"] >= v["Dropout-LRI"] + 0.05),
        ("Dropout-LI rpe >= 1.5 x Dropout-LRI rpe", rpe["Dropout-LI"] >= 1.5 * rpe["Dropout-LRI"]),
        ("RI-3D lateral < 0.7 x RI lateral", m["RI-3D"]["vel_lat_rmse_mps"] < 0.7 * m["RI"]["vel_lat_rmse_mps"]),
    ]
    bad = [c for c, ok in checks if not ok]
    for c, ok in checks:
        print("%s %s" % ("ok  " if ok else "FAIL", c))
    if bad:
        sys.exit(1)


if __name__ == "__main__":
    main()
