#!/usr/bin/python3
"""The ROAMER paper's plots for one demo output folder.

    /usr/bin/python3 tools/plot/roamer_plots.py DIR [--dropout 50 80] [--out DIR/plots]

Reads what `tools/roamer demo` leaves in DIR:
  DIR/truth.tum              truth pose at IMU rate (TUM: t x y z qx qy qz qw, t in s)
  DIR/truth_velocity.csv     t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,...
  DIR/<NAME>/trajectory.tum  estimate, NAME in LI RI LRI Dropout-LI Dropout-LRI RI-3D LRI-3D
  DIR/<NAME>/velocity.csv    header row; t_s,v_fwd_mps,v_lat_mps,v_vert_mps (more columns allowed)
                             (DDS-Dropout-LRI: the same run through the services)
and writes PNGs (150 dpi) into DIR/plots:
  xy_trajectories.png            truth, LI, LRI in x-y; start circle, end cross (paper Fig. 9)
  xy_trajectories_dropout.png    the same with LiDAR dropout, dropout stretch highlighted (Fig. 11)
  forward_velocity.png           forward velocity of truth, LI, RI, LRI over time (Fig. 10)
  forward_velocity_dropout.png   truth, Dropout-LI, Dropout-LRI, dropout window shaded (Fig. 12)
  forward_velocity_sq_error_dropout.png  squared forward-velocity error, Dropout-LI vs -LRI (Fig. 13)
  body_velocity_RI.png, body_velocity_RI-3D.png  forward/lateral/vertical of RI (forward-only
                                 factor) and RI-3D (radial factor) vs truth (Fig. 14)
A configuration whose files are missing or unreadable is skipped with a note on stderr; a plot
with no estimate left is not written. Times are seconds from the drive start (first truth stamp).
Estimates are compared with truth linearly interpolated at the estimate's stamps; stamps outside
the truth's span are dropped.
Uses Debian's python3-matplotlib and numpy (the system /usr/bin/python3).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CONFIGS = ["LI", "RI", "LRI", "Dropout-LI", "Dropout-LRI", "RI-3D", "LRI-3D", "DDS-Dropout-LRI"]
STYLE = {
    # Drawn over the estimates (zorder) so it stays visible where they are noisy.
    "truth": dict(color="black", lw=1.6, label="Truth (simulator)", zorder=4),
    "LI": dict(color="tab:blue", lw=1.2, label="LI"),
    "RI": dict(color="tab:green", lw=1.2, label="RI"),
    "LRI": dict(color="tab:red", lw=1.2, label="LRI"),
    "Dropout-LI": dict(color="tab:blue", lw=1.2, label="Dropout-LI"),
    "Dropout-LRI": dict(color="tab:red", lw=1.2, label="Dropout-LRI"),
    "DDS-Dropout-LRI": dict(color="tab:purple", lw=1.0, ls="--", label="DDS-Dropout-LRI (services)"),
    "RI-3D": dict(color="tab:orange", lw=1.2, label="RI-3D"),
    "LRI-3D": dict(color="tab:brown", lw=1.2, label="LRI-3D"),
}
DPI = 150
DROPOUT_COLOR = "tab:gray"


def note(msg):
    print("roamer_plots: " + msg, file=sys.stderr)


class InputError(Exception):
    pass


def read_tum(path):
    """N x 8 array (t, x, y, z, qx, qy, qz, qw), sorted by t, finite rows only."""
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            parts = s.replace(",", " ").split()
            if len(parts) != 8:
                raise InputError("%s:%d: expected 8 fields, got %d" % (path, n, len(parts)))
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                raise InputError("%s:%d: not a number" % (path, n))
    a = np.array(rows, dtype=float).reshape(-1, 8)
    a = a[np.all(np.isfinite(a), axis=1)]
    if len(a) < 2:
        raise InputError("%s: fewer than 2 poses" % path)
    return a[np.argsort(a[:, 0], kind="stable")]


def read_csv(path, required):
    """Dict column -> array for the `required` columns (by header name), sorted by t_s."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise InputError("%s: empty file" % path)
        missing = [c for c in required if c not in header]
        if missing:
            raise InputError("%s: missing column(s) %s (header: %s)" % (path, ", ".join(missing), ",".join(header)))
        idx = [header.index(c) for c in required]
        rows = []
        for n, row in enumerate(reader, 2):
            if not row or (len(row) == 1 and not row[0].strip()):
                continue
            try:
                rows.append([float(row[i]) for i in idx])
            except (ValueError, IndexError):
                raise InputError("%s:%d: malformed row" % (path, n))
    a = np.array(rows, dtype=float).reshape(-1, len(required))
    a = a[np.all(np.isfinite(a), axis=1)]
    if len(a) < 2:
        raise InputError("%s: fewer than 2 rows" % path)
    a = a[np.argsort(a[:, 0], kind="stable")]
    return {c: a[:, k] for k, c in enumerate(required)}


def load_run(d, name):
    """{'traj': tum array or None, 'vel': dict or None} or None when nothing is readable."""
    run = {"traj": None, "vel": None}
    base = os.path.join(d, name)
    if not os.path.isdir(base):
        note("skipping %s: no folder %s" % (name, base))
        return None
    for key, fname, loader in (
        ("traj", "trajectory.tum", lambda p: read_tum(p)),
        ("vel", "velocity.csv", lambda p: read_csv(p, ["t_s", "v_fwd_mps", "v_lat_mps", "v_vert_mps"])),
    ):
        path = os.path.join(base, fname)
        if not os.path.isfile(path):
            note("%s: no %s" % (name, path))
            continue
        try:
            run[key] = loader(path)
        except (InputError, OSError) as e:
            note("%s: skipping %s: %s" % (name, fname, e))
    if run["traj"] is None and run["vel"] is None:
        return None
    return run


def shade(ax, window, t_max):
    if window is None:
        return
    a, b = window
    ax.axvspan(a, min(b, t_max) if t_max is not None else b, color=DROPOUT_COLOR, alpha=0.18, lw=0,
               label="LiDAR dropout %g–%g s" % (a, b))


def mark_start_end(ax, xy):
    ax.plot(xy[0, 0], xy[0, 1], "o", ms=10, mfc="none", mec="dimgray", mew=2, label="Start", zorder=5)
    ax.plot(xy[-1, 0], xy[-1, 1], "x", ms=10, color="dimgray", mew=2, label="End", zorder=5)


def save(fig, out_dir, name, written):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    written.append(path)


def plot_xy(truth, runs, names, window, t0, title, out_dir, fname, written):
    present = [n for n in names if n in runs and runs[n]["traj"] is not None]
    if not present:
        note("not writing %s: none of %s has a trajectory" % (fname, ", ".join(names)))
        return
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    ax.plot(truth[:, 1], truth[:, 2], **STYLE["truth"])
    for n in present:
        tr = runs[n]["traj"]
        ax.plot(tr[:, 1], tr[:, 2], **STYLE[n])
        if window is not None:
            t = tr[:, 0] - t0
            sel = (t >= window[0]) & (t <= window[1])
            if np.any(sel):
                # The stretch estimated without LiDAR, drawn over the line it belongs to.
                ax.plot(tr[sel, 1], tr[sel, 2], color=STYLE[n]["color"], lw=4, alpha=0.35, solid_capstyle="round")
    if window is not None:
        t = truth[:, 0] - t0
        sel = (t >= window[0]) & (t <= window[1])
        if np.any(sel):
            ax.plot(truth[sel, 1], truth[sel, 2], color=DROPOUT_COLOR, lw=8, alpha=0.3, solid_capstyle="round",
                    label="Dropout %g–%g s (wide: truth, tinted: estimates)" % tuple(window), zorder=0)
    mark_start_end(ax, truth[:, 1:3])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    save(fig, out_dir, fname, written)


def plot_forward(truth_v, runs, names, window, t0, title, out_dir, fname, written):
    present = [n for n in names if n in runs and runs[n]["vel"] is not None]
    if not present:
        note("not writing %s: none of %s has a velocity.csv" % (fname, ", ".join(names)))
        return
    fig, ax = plt.subplots(figsize=(9, 4.5))
    tt = truth_v["t_s"] - t0
    shade(ax, window, tt[-1])
    ax.plot(tt, truth_v["vx_body"], **STYLE["truth"])
    for n in present:
        v = runs[n]["vel"]
        ax.plot(v["t_s"] - t0, v["v_fwd_mps"], **STYLE[n])
    ax.set_xlabel("time since start [s]")
    ax.set_ylabel("forward velocity (body x) [m/s]")
    ax.set_xlim(tt[0], tt[-1])
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    save(fig, out_dir, fname, written)


def truth_at(truth_v, column, t):
    """Truth `column` interpolated at stamps t (absolute s); mask of stamps within the truth span."""
    tt = truth_v["t_s"]
    inside = (t >= tt[0]) & (t <= tt[-1])
    return np.interp(t, tt, truth_v[column]), inside


def plot_sq_error(truth_v, runs, names, window, t0, out_dir, fname, written):
    present = [n for n in names if n in runs and runs[n]["vel"] is not None]
    if not present:
        note("not writing %s: none of %s has a velocity.csv" % (fname, ", ".join(names)))
        return
    fig, ax = plt.subplots(figsize=(9, 4.5))
    tt = truth_v["t_s"] - t0
    shade(ax, window, tt[-1])
    floor = 1e-6  # squared errors below this are drawn at it (log axis)
    for n in present:
        v = runs[n]["vel"]
        ref, inside = truth_at(truth_v, "vx_body", v["t_s"])
        e2 = (v["v_fwd_mps"] - ref) ** 2
        label = STYLE[n]["label"]
        if window is not None:
            t = v["t_s"] - t0
            sel = inside & (t >= window[0]) & (t <= window[1])
            if np.any(sel):
                label += " (dropout RMSE %.3f m/s)" % np.sqrt(np.mean(e2[sel]))
        style = dict(STYLE[n], label=label)
        ax.plot(v["t_s"][inside] - t0, np.maximum(e2[inside], floor), **style)
    ax.set_yscale("log")
    ax.set_xlabel("time since start [s]")
    ax.set_ylabel("squared forward-velocity error [m²/s²]")
    ax.set_xlim(tt[0], tt[-1])
    ax.grid(True, which="both", alpha=0.25)
    ax.set_title("Squared forward-velocity error in the dropout test")
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    fig.tight_layout()
    save(fig, out_dir, fname, written)


def plot_body(truth_v, runs, name, t0, title, out_dir, fname, written):
    if name not in runs or runs[name]["vel"] is None:
        note("not writing %s: %s has no velocity.csv" % (fname, name))
        return
    v = runs[name]["vel"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True)
    tt = truth_v["t_s"] - t0
    for ax, est_col, truth_col, what in zip(
        axes,
        ["v_fwd_mps", "v_lat_mps", "v_vert_mps"],
        ["vx_body", "vy_body", "vz_body"],
        ["forward (x)", "lateral (y, left)", "vertical (z, up)"],
    ):
        ref, inside = truth_at(truth_v, truth_col, v["t_s"])
        rmse = np.sqrt(np.mean((v[est_col][inside] - ref[inside]) ** 2)) if np.any(inside) else float("nan")
        ax.plot(tt, truth_v[truth_col], **STYLE["truth"])
        ax.plot(v["t_s"] - t0, v[est_col], **dict(STYLE[name], label="%s (RMSE %.3f m/s)" % (name, rmse)))
        ax.set_ylabel("%s [m/s]" % what)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, framealpha=0.85)
    axes[-1].set_xlabel("time since start [s]")
    axes[-1].set_xlim(tt[0], tt[-1])
    axes[0].set_title(title)
    fig.tight_layout()
    save(fig, out_dir, fname, written)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir", help="demo output folder (truth.tum, truth_velocity.csv, <NAME>/...)")
    ap.add_argument("--dropout", nargs=2, type=float, metavar=("START_S", "END_S"), default=[50.0, 80.0],
                    help="LiDAR dropout window, seconds from the first truth stamp (default 50 80)")
    ap.add_argument("--out", help="output folder (default DIR/plots)")
    args = ap.parse_args(argv)
    if not (args.dropout[0] < args.dropout[1]):
        ap.error("--dropout START must be before END")
    d = args.dir
    out_dir = args.out or os.path.join(d, "plots")
    try:
        truth = read_tum(os.path.join(d, "truth.tum"))
        truth_v = read_csv(os.path.join(d, "truth_velocity.csv"), ["t_s", "vx_body", "vy_body", "vz_body"])
    except (InputError, OSError) as e:
        note("cannot plot without truth: %s" % e)
        return 1
    t0 = truth[0, 0]
    runs = {}
    for name in CONFIGS:
        r = load_run(d, name)
        if r is not None:
            runs[name] = r
    os.makedirs(out_dir, exist_ok=True)
    window = tuple(args.dropout)
    written = []
    plot_xy(truth, runs, ["LI", "LRI"], None, t0, "Position, nominal conditions", out_dir,
            "xy_trajectories.png", written)
    plot_xy(truth, runs, ["Dropout-LI", "Dropout-LRI", "DDS-Dropout-LRI"], window, t0,
            "Position with LiDAR dropout", out_dir, "xy_trajectories_dropout.png", written)
    plot_forward(truth_v, runs, ["LI", "RI", "LRI"], None, t0, "Forward velocity, nominal conditions", out_dir,
                 "forward_velocity.png", written)
    plot_forward(truth_v, runs, ["Dropout-LI", "Dropout-LRI", "DDS-Dropout-LRI"], window, t0,
                 "Forward velocity with LiDAR dropout", out_dir, "forward_velocity_dropout.png", written)
    plot_sq_error(truth_v, runs, ["Dropout-LI", "Dropout-LRI"], window, t0, out_dir,
                  "forward_velocity_sq_error_dropout.png", written)
    plot_body(truth_v, runs, "RI", t0, "Body-frame velocity: RI (forward-velocity factor) vs truth", out_dir,
              "body_velocity_RI.png", written)
    plot_body(truth_v, runs, "RI-3D", t0, "Body-frame velocity: RI-3D (radial-speed factor) vs truth", out_dir,
              "body_velocity_RI-3D.png", written)
    for p in written:
        print(p)
    if not written:
        note("no plot written: no configuration had readable estimates")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
