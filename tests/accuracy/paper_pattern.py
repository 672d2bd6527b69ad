#!/usr/bin/python3
"""The paper's pattern on one fixed-seed simulated drive, through the offline runner. LRI, RI and
Dropout-LRI use the paper's forward-velocity factor; the -3D runs the radial-speed factor.

  nominal:  LRI forward-velocity RMSE <= LI's + 0.02 m/s; LRI-3D RPE <= LI's + 10 %, LRI (forward)
            RPE <= 1.4 x LI's (the forward factor ignores lateral velocity, a model error that
            costs RPE when the LiDAR is as good as here: measured 0.63-1.26 x)
  dropout:  Dropout-LRI keeps its velocity error (<= LRI's + 0.05 m/s) and stays far better than
            Dropout-LI in RPE (Dropout-LRI-3D <= 0.4 x, Dropout-LRI <= 0.7 x Dropout-LI's; paper
            0.405 / 1.661 = 0.24), while Dropout-LI is clearly worse in velocity (>= 1.3 x LI's and
            >= Dropout-LRI's + 0.05 m/s). Not reproduced: the paper's Dropout-LRI RPE is 1.16 x its
            nominal; here it is 2.8-2.9 x (radial) of a nominal RPE that is ~8 x lower than the
            paper's (0.035-0.040 m per 10 m), so that ratio is not asserted.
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
    "LRI-3D": ["--mode", "LRI", "--radar-factor", "radial"],
    "RI": ["--mode", "RI", "--radar-factor", "forward"],
    "RI-3D": ["--mode", "RI", "--radar-factor", "radial"],
    "Dropout-LI": ["--mode", "LI", "--dropout", "50", "80"],
    "Dropout-LRI": ["--mode", "LRI", "--radar-factor", "forward", "--dropout", "50", "80"],
    "Dropout-LRI-3D": ["--mode", "LRI", "--radar-factor", "radial", "--dropout", "50", "80"],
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
        ("LRI-3D rpe <= 1.1 x LI rpe", rpe["LRI-3D"] <= 1.1 * rpe["LI"]),
        ("LRI rpe <= 1.4 x LI rpe", rpe["LRI"] <= 1.4 * rpe["LI"]),
        ("Dropout-LRI vel <= LRI vel + 0.05", v["Dropout-LRI"] <= v["LRI"] + 0.05),
        ("Dropout-LRI-3D vel <= LRI-3D vel + 0.05", v["Dropout-LRI-3D"] <= v["LRI-3D"] + 0.05),
        ("Dropout-LRI-3D rpe <= 0.4 x Dropout-LI rpe", rpe["Dropout-LRI-3D"] <= 0.4 * rpe["Dropout-LI"]),
        ("Dropout-LRI rpe <= 0.7 x Dropout-LI rpe", rpe["Dropout-LRI"] <= 0.7 * rpe["Dropout-LI"]),
        ("Dropout-LI vel >= 1.3 x LI vel", v["Dropout-LI"] >= 1.3 * v["LI"]),
        ("Dropout-LI vel >= Dropout-LRI vel + 0.05", v["Dropout-LI"] >= v["Dropout-LRI"] + 0.05),
        ("RI-3D lateral < 0.7 x RI lateral", m["RI-3D"]["vel_lat_rmse_mps"] < 0.7 * m["RI"]["vel_lat_rmse_mps"]),
    ]
    bad = [c for c, ok in checks if not ok]
    for c, ok in checks:
        print("%s %s" % ("ok  " if ok else "FAIL", c))
    if bad:
        sys.exit(1)


if __name__ == "__main__":
    main()
