#!/usr/bin/python3
"""The main job: the paper's experiment through the real services, recorded, evaluated, plotted.

  tools/roamer demo [--scenario FILE] [--seed N] [--out DIR] [--rate R] [--secure]

1. generates the simulated drive (or reuses it when scenario, vehicle and seed are identical);
2. starts the five services as separate processes on a private DDS domain, replays the drive
   through them at `rate` times real time, kills the LiDAR bridge (SIGKILL) at 50 s of drive time
   and restarts it at 80 s, and records every topic (MCAP); with --secure under the DDS-Security
   profile, with identities freshly provisioned into OUT/security (tools/security/roamer_provision);
3. runs the offline runner for LI, RI, LRI, Dropout-LI, Dropout-LRI (paper, forward-velocity
   factors) and RI-3D, LRI-3D (radial-speed factors);
4. evaluates every run against the truth and prints the paper's four tables beside the DDS run's
   figures, writing metrics.json and metrics.md;
5. writes the paper's plots (plots/*.png).
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import orchestra  # noqa: E402

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The paper's LiDAR dropout (Sec. IV-C): dataset time [s] of its start and end, used by the offline
# dropout runs, the DDS run's SIGKILL/restart of the bridge, the tables and the plots.
DROPOUT_START_S, DROPOUT_END_S = 50.0, 80.0
DROPOUT_ARGS = ["--dropout", "%g" % DROPOUT_START_S, "%g" % DROPOUT_END_S]
OFFLINE_RUNS = [
    ("LI", ["--mode", "LI"]),
    ("RI", ["--mode", "RI", "--radar-factor", "forward"]),
    ("LRI", ["--mode", "LRI", "--radar-factor", "forward"]),
    ("Dropout-LI", ["--mode", "LI"] + DROPOUT_ARGS),
    ("Dropout-LRI", ["--mode", "LRI", "--radar-factor", "forward"] + DROPOUT_ARGS),
    ("RI-3D", ["--mode", "RI", "--radar-factor", "radial"]),
    ("LRI-3D", ["--mode", "LRI", "--radar-factor", "radial"]),
]
METRIC_KEYS = ["rpe10_full_rmse", "rpe10_full_std", "rpe10_trans_rmse_m", "rpe10_trans_std_m", "ape_trans_rmse_m",
               "vel_fwd_rmse_mps", "vel_fwd_std_mps", "vel_lat_rmse_mps", "vel_vert_rmse_mps"]


def progress(step, total, text):
    print("[demo %d/%d] %s" % (step, total, text), flush=True)


def fail(text, log=None):
    print("[demo] FAILED: " + text, file=sys.stderr)
    if log:
        print("[demo] see " + log, file=sys.stderr)
        try:
            with open(log, errors="replace") as f:
                print("".join(f.readlines()[-25:]), file=sys.stderr)
        except OSError:
            pass
    sys.exit(1)


def run(argv, log, what):
    with open(log, "w") as f:
        f.write("$ " + " ".join(argv) + "\n")
        f.flush()
        r = subprocess.run(argv, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        fail("%s (exit %d)" % (what, r.returncode), log)


def sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def ensure_dataset(build, scenario, seed, vehicle, out, logs):
    ds = os.path.join(out, "dataset")
    stamp = os.path.join(out, "dataset.key")
    key = "%s %s %d" % (sha(scenario), sha(vehicle), seed)
    if os.path.exists(os.path.join(ds, "manifest.yaml")) and os.path.exists(stamp) and open(stamp).read() == key:
        return ds, True
    shutil.rmtree(ds, ignore_errors=True)
    run([os.path.join(build, "tools/sim/roamer_sim"), "--scenario", scenario, "--vehicle", vehicle, "--seed",
         str(seed), "--out", ds], os.path.join(logs, "roamer_sim.log"), "dataset generation")
    with open(stamp, "w") as f:
        f.write(key)
    return ds, False


def ensure_radar(build, ds, out, logs):
    log = os.path.join(ds, "radar_velocity.log")
    stamp = os.path.join(out, "radar.key")
    key = sha(os.path.join(SRC, "config/radar_driver.yaml")) + " " + sha(os.path.join(ds, "manifest.yaml"))
    if os.path.exists(log) and os.path.exists(stamp) and open(stamp).read() == key:
        return log, True
    run([os.path.join(build, "tools/offline/roamer_radar_offline"), "--dataset", ds, "--out", log],
        os.path.join(logs, "roamer_radar_offline.log"), "radar pass")
    with open(stamp, "w") as f:
        f.write(key)
    return log, False


def evaluate(build, out, name, logs, t_window=None):
    d = os.path.join(out, name)
    js = os.path.join(d, "metrics.json")
    argv = [os.path.join(build, "tools/eval/roamer_eval"), "--truth", os.path.join(out, "truth.tum"), "--truth-vel",
            os.path.join(out, "truth_velocity.csv"), "--est", os.path.join(d, "trajectory.tum"), "--est-vel",
            os.path.join(d, "velocity.csv"), "--json", js, "--align", "se3"]
    run(argv, os.path.join(logs, "eval_%s.log" % name), "evaluation of " + name)
    with open(js) as f:
        return json.load(f)


def provision(out, logs):
    """Fresh CAs, governance, identities and permissions for one secure run."""
    sec = os.path.join(out, "security")
    shutil.rmtree(sec, ignore_errors=True)
    run([os.path.join(SRC, "tools/security/roamer_provision"), "init", sec], os.path.join(logs, "provision.log"),
        "provisioning of the DDS-Security identities")
    return sec


def dds_run(build, ds, out, logs, rate, domain, security_dir=None):
    """The paper's dropout as a process fault: SIGKILL the bridge at its start, restart it at its end."""
    run_dir = os.path.join(out, "dds_run")
    shutil.rmtree(run_dir, ignore_errors=True)
    topics = ["roamer/imu", "roamer/radar_velocity", "roamer/lidar_odometry", "roamer/state", "roamer/state_smoothed",
              "roamer/sensor_status", "roamer/health"]
    sset = orchestra.ServiceSet(build, SRC, ds, run_dir, domain, rate=rate, record_topics=topics,
                                security_dir=security_dir)
    duration = float(manifest_value(ds, "duration_s"))
    sset.start_all()
    try:
        t_kill, t_restart = sset.host_time_of(DROPOUT_START_S), sset.host_time_of(DROPOUT_END_S)
        t_end = sset.host_time_of(duration) + 3.0
        killed = restarted = False
        last_print = 0
        while time.time() < t_end:
            time.sleep(0.1)
            now = time.time()
            if not killed and now >= t_kill:
                sset.kill("lidar_bridge", signal.SIGKILL)
                killed = True
            if killed and not restarted and now >= t_restart:
                sset.start("lidar_bridge", offset_s=80.0)
                restarted = True
            dead = sset.check_alive(["fusion_smoother", "supervisor", "radar_driver"] +
                                    ([] if (killed and not restarted) else []))
            if dead and now < sset.host_time_of(duration) - 1.0:
                name = dead[0]
                fail("service %s exited during the DDS run" % name, sset.log_path(name))
            if now - last_print > 10:
                last_print = now
                print("[demo]   drive time %5.1f s of %.0f s%s" % (max(0.0, sset.drive_time_now()), duration,
                      " (LiDAR bridge killed)" if killed and not restarted else ""), flush=True)
    finally:
        sset.stop_all()
    d = os.path.join(out, "DDS-Dropout-LRI")
    os.makedirs(d, exist_ok=True)
    shutil.copy(os.path.join(run_dir, "dds.tum"), os.path.join(d, "trajectory.tum"))
    shutil.copy(os.path.join(run_dir, "dds_velocity.csv"), os.path.join(d, "velocity.csv"))
    for name in orchestra.SERVICES + ["recorder", "state_logger"]:
        if os.path.exists(sset.log_path(name)):
            shutil.copy(sset.log_path(name), os.path.join(logs, "dds_" + name + ".log"))
    if os.path.exists(os.path.join(run_dir, "recording.mcap")):
        shutil.copy(os.path.join(run_dir, "recording.mcap"), os.path.join(out, "recording.mcap"))
    return fault_figures(run_dir, sset, t_kill, t_restart)


def fault_figures(run_dir, sset, t_kill, t_restart):
    import csv
    arrivals = []
    with open(os.path.join(run_dir, "dds_arrivals.csv")) as f:
        for row in csv.DictReader(f):
            arrivals.append(float(row["host_s"]))
    gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
    status = []
    with open(os.path.join(run_dir, "dds_status.csv")) as f:
        status = list(csv.DictReader(f))
    detect = next((float(r["host_s"]) - t_kill for r in status
                   if r["sensor"] == "lidar" and r["state"] == "2" and float(r["host_s"]) >= t_kill), None)
    recovered = next((float(r["host_s"]) - t_restart for r in status
                      if r["sensor"] == "lidar" and r["state"] == "0" and float(r["host_s"]) >= t_restart), None)
    after = [g for a, g in zip(arrivals, gaps) if a > sset.h0 + 2.0]
    return {"lidar_dropout_detect_s": detect, "state_max_gap_s": max(after) if after else None,
            "lidar_recovered_s": recovered, "rate_factor": sset.rate, "states": len(arrivals)}


manifest_value = orchestra.manifest_value


def table(title, rows, cols):
    lines = ["**%s**" % title, "", "| Method | " + " | ".join(c[0] for c in cols) + " |",
             "|---|" + "---|" * len(cols)]
    for name, m in rows:
        vals = []
        for _, key in cols:
            v = m.get(key)
            vals.append("%.3f" % v if isinstance(v, (int, float)) else "n/a")
        lines.append("| %s | %s |" % (name, " | ".join(vals)))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(SRC, "build"))
    ap.add_argument("--scenario", default=os.path.join(SRC, "config/scenarios/default.yaml"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=os.path.join(SRC, "out/demo"))
    ap.add_argument("--rate", type=float, default=2.0, help="replay rate factor of the DDS run (default 2)")
    ap.add_argument("--domain", type=int, default=90 + os.getpid() % 40)
    ap.add_argument("--skip-dds", action="store_true", help="offline configurations only")
    ap.add_argument("--secure", action="store_true",
                    help="DDS run under the DDS-Security profile with freshly provisioned identities")
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    total = 6
    t0 = time.time()
    vehicle = os.path.join(SRC, "config/vehicle.yaml")
    progress(1, total, "simulated drive: %s, seed %d" % (os.path.relpath(a.scenario, SRC), a.seed))
    ds, reused = ensure_dataset(a.build, a.scenario, a.seed, vehicle, out, logs)
    print("[demo]   %s %s (%.0f m in %.1f s)" % ("reused" if reused else "wrote", ds, float(manifest_value(ds, "distance_m")),
                                             float(manifest_value(ds, "duration_s"))), flush=True)
    shutil.copy(os.path.join(ds, "truth.tum"), os.path.join(out, "truth.tum"))
    shutil.copy(os.path.join(ds, "truth_velocity.csv"), os.path.join(out, "truth_velocity.csv"))
    progress(2, total, "radar: synthesising and processing every beam (CA-CFAR + consensus)")
    radar_log, reused = ensure_radar(a.build, ds, out, logs)
    faults = {}
    if not a.skip_dds:
        security_dir = provision(out, logs) if a.secure else None
        progress(3, total, "DDS run%s: 5 services on domain %d at %.1fx real time, LiDAR bridge SIGKILL at %g s, "
                 "restart at %g s" % (" (secure profile, identities in %s)" % security_dir if a.secure else "",
                                     a.domain, a.rate, DROPOUT_START_S, DROPOUT_END_S))
        faults = dds_run(a.build, ds, out, logs, a.rate, a.domain, security_dir)
    progress(4, total, "offline runner: " + ", ".join(n for n, _ in OFFLINE_RUNS))

    def offline(item):
        name, args = item
        d = os.path.join(out, name)
        os.makedirs(d, exist_ok=True)
        run([os.path.join(a.build, "tools/offline/roamer_offline"), "--dataset", ds, "--out", d, "--radar-log",
             radar_log, "--config-dir", os.path.join(SRC, "config")] + args, os.path.join(logs, "offline_%s.log" % name),
            "offline run " + name)
        return name

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as ex:
        for name in ex.map(offline, OFFLINE_RUNS):
            print("[demo]   %s done" % name, flush=True)
    progress(5, total, "evaluation (APE, RPE 10 m, body-frame velocity errors)")
    runs = {}
    names = [n for n, _ in OFFLINE_RUNS] + ([] if a.skip_dds else ["DDS-Dropout-LRI"])
    for name in names:
        runs[name] = evaluate(a.build, out, name, logs)
        run_json = os.path.join(out, name, "run.json")  # offline runs only
        if os.path.exists(run_json):
            with open(run_json) as f:
                runs[name]["offline"] = json.load(f)
    radar = radar_figures(a.build, ds, radar_log, logs)
    metrics = {"scenario": os.path.relpath(a.scenario, SRC), "seed": a.seed, "runs": runs, "radar": radar,
               "faults": faults, "dds_profile": "secure" if a.secure else "simple"}
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump(metrics, f, indent=2)
    dropout_rows = [(n, runs[n]) for n in ["Dropout-LI", "Dropout-LRI", "DDS-Dropout-LRI"] if n in runs]
    md = "\n\n".join([
        table("Transform RPE with 10 m delta, normal operating conditions (paper Table 2: LI 0.342, LRI 0.348)",
              [(n, runs[n]) for n in ["LI", "LRI", "LRI-3D"]], [("RMSE [-]", "rpe10_full_rmse"), ("Std. Dev. [-]", "rpe10_full_std")]),
        table("Forward velocity error, normal operating conditions (paper Table 3: LI 0.159, RI 0.180, LRI 0.162 m/s)",
              [(n, runs[n]) for n in ["LI", "RI", "LRI", "RI-3D", "LRI-3D"]],
              [("RMSE [m/s]", "vel_fwd_rmse_mps"), ("Std. Dev. [m/s]", "vel_fwd_std_mps")]),
        table("Transform RPE with 10 m delta, with dropout %g-%g s (paper Table 4: Dropout-LI 1.661, Dropout-LRI 0.405)"
              % (DROPOUT_START_S, DROPOUT_END_S),
              dropout_rows, [("RMSE [-]", "rpe10_full_rmse"), ("Std. Dev. [-]", "rpe10_full_std")]),
        table("Forward velocity error, with dropout %g-%g s (paper Table 5: Dropout-LI 0.185, Dropout-LRI 0.162 m/s)"
              % (DROPOUT_START_S, DROPOUT_END_S),
              dropout_rows, [("RMSE [m/s]", "vel_fwd_rmse_mps"), ("Std. Dev. [m/s]", "vel_fwd_std_mps")]),
        table("All runs", list(runs.items()), [(k, k) for k in METRIC_KEYS]),
        "**Radar** beams %s, accepted %s, accepted RMS error %s m/s, outlier rate %s" % (
            radar.get("beams"), radar.get("accepted"), fmt(radar.get("accepted_rms_error_mps")), fmt(radar.get("outlier_rate"))),
        "**DDS run faults** (rate %sx): LiDAR dropout detected %s s after SIGKILL, largest State gap %s s, LiDAR ok "
        "again %s s after restart" % (faults.get("rate_factor"), fmt(faults.get("lidar_dropout_detect_s")),
                                      fmt(faults.get("state_max_gap_s")), fmt(faults.get("lidar_recovered_s")))
        if faults else "(DDS run skipped)",
    ])
    with open(os.path.join(out, "metrics.md"), "w") as f:
        f.write(md + "\n")
    print("\n" + md + "\n", flush=True)
    progress(6, total, "plots")
    run(["/usr/bin/python3", os.path.join(SRC, "tools/plot/roamer_plots.py"), out] + DROPOUT_ARGS,
        os.path.join(logs, "plots.log"), "plots")
    print("[demo] done in %.0f s: results in %s (metrics.json, metrics.md, plots/, recording.mcap, logs/)" %
          (time.time() - t0, out), flush=True)


def fmt(v):
    return "%.3f" % v if isinstance(v, (int, float)) else "n/a"


def radar_figures(build, ds, radar_log, logs):
    """Acceptance, RMS error and outlier rate of the radar pass against the truth (tool output)."""
    exe = os.path.join(build, "tools/offline/roamer_radar_eval")
    if not os.path.exists(exe):
        return {}
    js = os.path.join(logs, "radar_eval.json")
    run([exe, "--dataset", ds, "--radar-log", radar_log, "--json", js], os.path.join(logs, "radar_eval.log"),
        "radar evaluation")
    with open(js) as f:
        return json.load(f)


if __name__ == "__main__":
    main()
