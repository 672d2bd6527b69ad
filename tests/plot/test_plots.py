#!/usr/bin/python3
"""tools/plot/roamer_plots.py on a synthetic demo folder: every PNG is written, has the right size
and real content, depends on its data; missing or malformed inputs are skipped with a note."""
import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import unittest

import numpy as np

ARGS = None
EXPECTED = {  # name -> (width, height) at 150 dpi
    "xy_trajectories.png": (1125, 975),
    "xy_trajectories_dropout.png": (1125, 975),
    "forward_velocity.png": (1350, 675),
    "forward_velocity_dropout.png": (1350, 675),
    "forward_velocity_sq_error_dropout.png": (1350, 675),
    "body_velocity_RI.png": (1350, 1125),
    "body_velocity_RI-3D.png": (1350, 1125),
}


ALL = ("LI", "RI", "LRI", "Dropout-LI", "Dropout-LRI", "RI-3D", "LRI-3D")


def make_demo(d, seed, configs=ALL):
    """A 120 s drive at 20 Hz with plausible estimates (LI drifts in the 50-80 s dropout). Each
    configuration has its own random stream, so leaving one out changes no other."""
    if os.path.exists(d):
        shutil.rmtree(d)
    os.makedirs(d)
    t0 = 1765700000.0
    dt = 0.05
    t = np.arange(0.0, 120.0, dt)
    speed = 5.0 + 2.0 * np.sin(0.05 * t)
    yaw = 0.3 * np.sin(0.04 * t) + 0.01 * t
    x = np.cumsum(speed * np.cos(yaw)) * dt
    y = np.cumsum(speed * np.sin(yaw)) * dt
    z = 0.5 * np.sin(0.02 * t)
    vy_b = 0.05 * np.sin(0.3 * t)
    vz_b = 0.02 * np.sin(0.5 * t)

    def write_tum(path, tt, xx, yy, zz, yw):
        with open(path, "w") as f:
            f.write("# t x y z qx qy qz qw\n")
            for k in range(len(tt)):
                f.write("%.6f %.4f %.4f %.4f 0 0 %.9f %.9f\n" % (t0 + tt[k], xx[k], yy[k], zz[k],
                                                                np.sin(yw[k] / 2), np.cos(yw[k] / 2)))

    write_tum(os.path.join(d, "truth.tum"), t, x, y, z, yaw)
    with open(os.path.join(d, "truth_velocity.csv"), "w") as f:
        f.write("t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body\n")
        for k in range(len(t)):
            f.write("%.6f,%.4f,%.4f,0,%.4f,%.4f,%.4f,0,0,0.01\n" % (t0 + t[k], speed[k] * np.cos(yaw[k]),
                                                                   speed[k] * np.sin(yaw[k]), speed[k],
                                                                   vy_b[k], vz_b[k]))
    in_drop = (t >= 50) & (t <= 80)
    for name in configs:
        rng = np.random.default_rng([seed, ALL.index(name)])
        dx = np.cumsum(rng.normal(0, 0.015, len(t)))
        dy = np.cumsum(rng.normal(0, 0.015, len(t)))
        fwd_noise = {"RI": 0.18, "RI-3D": 0.17}.get(name, 0.15)
        vf = speed + rng.normal(0, fwd_noise, len(t))
        vl = vy_b + rng.normal(0, 0.3 if name == "RI" else 0.05, len(t)) + (0.4 if name == "RI" else 0.0)
        vv = vz_b + rng.normal(0, 0.2 if name == "RI" else 0.03, len(t))
        if name == "Dropout-LI":
            s = np.where(in_drop, t - 50, 0.0)
            dx = dx + 0.01 * s ** 2
            dy = dy - 0.006 * s ** 2
            vf = vf + np.where(in_drop, 0.04 * s, 0.0)
        if name == "Dropout-LRI":
            s = np.where(in_drop, t - 50, 0.0)
            dx = dx + 0.0008 * s ** 2
        os.makedirs(os.path.join(d, name))
        write_tum(os.path.join(d, name, "trajectory.tum"), t, x + dx, y + dy, z, yaw)
        with open(os.path.join(d, name, "velocity.csv"), "w") as f:
            f.write("t_s,v_fwd_mps,v_lat_mps,v_vert_mps,mode\n")  # an extra column, read by name
            for k in range(len(t)):
                f.write("%.6f,%.4f,%.4f,%.4f,4\n" % (t0 + t[k], vf[k], vl[k], vv[k]))


def run(d, *extra):
    return subprocess.run([sys.executable, ARGS.script, d, "--dropout", "50", "80", *extra],
                          capture_output=True, text=True, timeout=120)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class PlotTest(unittest.TestCase):
    def test_all_plots_written_with_content(self):
        import matplotlib.image as mpimg

        d = os.path.join(ARGS.work, "full")
        make_demo(d, 1)
        r = run(d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("skipping DDS-Dropout-LRI", r.stderr)  # the one configuration left out
        for name, (w, h) in EXPECTED.items():
            p = os.path.join(d, "plots", name)
            self.assertTrue(os.path.isfile(p), name)
            self.assertGreater(os.path.getsize(p), 20000, name)
            img = mpimg.imread(p)
            self.assertEqual(img.shape[:2], (h, w), name)
            # Real content: many distinct colours, not a blank canvas.
            rgb = (img[:, :, :3] * 255).astype(np.uint8).reshape(-1, 3)
            self.assertGreater(len(np.unique(rgb, axis=0)), 200, name)
            self.assertGreater(float(img[:, :, :3].std()), 0.03, name)
        self.assertEqual(sorted(os.listdir(os.path.join(d, "plots"))), sorted(EXPECTED))

    def test_plots_depend_on_their_data_and_missing_runs_are_skipped(self):
        a = os.path.join(ARGS.work, "full")  # written by the test above with seed 1
        if not os.path.isfile(os.path.join(a, "plots", "forward_velocity.png")):
            make_demo(a, 1)
            self.assertEqual(run(a).returncode, 0)
        b = os.path.join(ARGS.work, "partial")
        make_demo(b, 1, configs=("LI", "LRI", "Dropout-LI", "Dropout-LRI"))
        rb = run(b)
        self.assertEqual(rb.returncode, 0, rb.stderr)
        # Same truth and LI/LRI data: identical nominal x-y plot; RI missing changes the velocity plot.
        self.assertEqual(digest(os.path.join(a, "plots", "xy_trajectories.png")),
                         digest(os.path.join(b, "plots", "xy_trajectories.png")))
        self.assertNotEqual(digest(os.path.join(a, "plots", "forward_velocity.png")),
                            digest(os.path.join(b, "plots", "forward_velocity.png")))
        self.assertFalse(os.path.exists(os.path.join(b, "plots", "body_velocity_RI.png")))
        self.assertIn("not writing body_velocity_RI.png", rb.stderr)
        self.assertIn("skipping RI-3D", rb.stderr)

    def test_malformed_inputs_are_notes_not_crashes(self):
        d = os.path.join(ARGS.work, "bad")
        make_demo(d, 3, configs=("LI", "LRI", "RI"))
        with open(os.path.join(d, "RI", "velocity.csv"), "w") as f:
            f.write("t_s,v_forward\n1,2\n3,4\n")
        with open(os.path.join(d, "LRI", "trajectory.tum"), "a") as f:
            f.write("1 2 three 4 0 0 0 1\n")
        r = run(d)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("missing column(s) v_fwd_mps", r.stderr)
        self.assertIn("not a number", r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(d, "plots", "xy_trajectories.png")))
        self.assertFalse(os.path.exists(os.path.join(d, "plots", "body_velocity_RI.png")))

    def test_no_truth_is_a_clear_error(self):
        d = os.path.join(ARGS.work, "empty")
        os.makedirs(d, exist_ok=True)
        r = run(d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("cannot plot without truth", r.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--script", required=True)
    ap.add_argument("--work", required=True)
    ARGS, rest = ap.parse_known_args()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("SKIPPED: %s has no matplotlib (apt-get install python3-matplotlib)" % sys.executable)
        sys.exit(77)
    os.makedirs(ARGS.work, exist_ok=True)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
