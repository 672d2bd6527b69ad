#!/usr/bin/python3
"""Load test: the service set under CPU load (the fault suite's machinery, test_faults.py).

  hog_1x    the default drive at 1x through all five services, a CPU hog on every core at normal
            priority (stress-ng --cpu N), the LiDAR bridge SIGKILLed at 50 s and restarted at 80 s
  overload  the drive replayed faster than the machine can follow (--overload-rate, default 4x)
            under the same hog, 60 s of drive

Asserted: the State never stops (largest gap at the subscriber <= 0.5 s, both cases); hog_1x:
forward-velocity RMSE <= 1.5 x the quiet run's and no radar dropout declared (the radar driver
was never stopped); overload: the overload shows: the smoothed output fell behind the IMU-rate
State (newest State stamp - smoothed stamp at its arrival, > 0.5 s at some point), and where the
State carries the estimator's own flags (STATE_FLAG_BEHIND / STATE_FLAG_ESTIMATOR_DEGRADED in
idl/State.idl) that they were raised.

The quiet reference is roamer_offline on the same dataset, the same config and the same dropout:
a quiet DDS run reproduces it (the fault suite's kill9_lidar checks exactly that), and it costs
seconds instead of a second drive. Recorded, not asserted: State gap percentiles (the goal with
real-time priorities is a largest gap <= 10 ms), the smoother's lag, the threads' scheduling as the
services logged it. The subscriber (roamer_state_logger) runs at SCHED_FIFO 50 where permitted, as
a planner would: otherwise the gaps measured are its own starvation. Report: OUT/load.json and a
printed table.

  test_load.py --build BUILD --datasets DIR --out DIR [--only hog_1x,overload] [--overload-rate R]
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import test_faults as tf  # noqa: E402

orchestra = tf.orchestra
SRC = tf.SRC
VEL_RMSE_FACTOR = 1.5
OVERLOAD_BEHIND_S = 0.5


def percentiles(values, qs=(0.5, 0.9, 0.99, 0.999, 1.0)):
    if not values:
        return {}
    v = sorted(values)
    return {("p%g" % (q * 100)).replace(".", "_") if q < 1 else "max": v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]
            for q in qs}


def state_gaps(arrivals, t_from, t_to):
    return [b[0] - a[0] for a, b in zip(arrivals, arrivals[1:]) if a[0] >= t_from and b[0] <= t_to]


def smoother_lag(run_dir, t_from, t_to):
    """[(host_s, newest State stamp - smoothed stamp)] over the case: how far the solver is behind."""
    rows = tf.read_csv(os.path.join(run_dir, "dds_smoothed_arrivals.csv"))
    return [(float(r["host_s"]), float(r["state_stamp_s"]) - float(r["stamp_s"])) for r in rows
            if t_from <= float(r["host_s"]) <= t_to and float(r["state_stamp_s"]) > 0]


def state_flag(name):
    """Value of STATE_FLAG_<name> in idl/State.idl, None where this tree has no such flag."""
    with open(os.path.join(SRC, "idl/State.idl")) as f:
        m = re.search(r"STATE_FLAG_%s\s*=\s*(\d+)" % name, f.read())
    return int(m.group(1)) if m else None


def thread_policies(run_dir):
    """The `realtime:` line each service logged at start (its threads' policies)."""
    out = {}
    for name in orchestra.SERVICES:
        try:
            with open(os.path.join(run_dir, name + ".log"), errors="replace") as f:
                for line in f:
                    if " realtime: " in line and "threads:" in line:
                        out[name] = line.split("threads:", 1)[1].strip()
        except OSError:
            pass
    return out


class Hog:
    """stress-ng --cpu N at normal priority, as its own process group (orchestra cleans it up on
    any exit), with its own timeout so it cannot outlive a crashed test either."""

    def __init__(self, run_dir, seconds):
        exe = shutil.which("stress-ng")
        if not exe:
            raise RuntimeError("stress-ng not installed (Debian package stress-ng; tools/roamer deps)")
        n = os.cpu_count() or 1
        self.proc = orchestra.Proc("hog", [exe, "--cpu", str(n), "--cpu-method", "matrixprod", "--timeout",
                                           "%ds" % int(seconds)], dict(os.environ), os.path.join(run_dir, "hog.log"))
        self.cores = n

    def wait_busy(self, timeout=10.0):
        """Until the hog's workers exist (stress-ng forks N children)."""
        t_end = time.time() + timeout
        while time.time() < t_end:
            r = subprocess.run(["pgrep", "-g", str(self.proc.p.pid)], capture_output=True, text=True)
            if len(r.stdout.split()) >= self.cores + 1:
                return True
            time.sleep(0.1)
        return False

    def stop(self):
        self.proc.stop(grace=3.0)


SUBSCRIBER_FIFO_PRIORITY = 50


def fifo_all_threads(proc, priority=SUBSCRIBER_FIFO_PRIORITY):
    """SCHED_FIFO for every thread of a subscriber process (chrt -a) once its participant's threads
    exist (at most 5 s); returns the policy it got."""
    t_end = time.time() + 5.0
    while time.time() < t_end and len(os.listdir("/proc/%d/task" % proc.p.pid)) < 3:
        time.sleep(0.05)
    r = subprocess.run(["chrt", "-a", "-f", "-p", str(priority), str(proc.p.pid)], capture_output=True, text=True)
    return "SCHED_FIFO %d" % priority if r.returncode == 0 else "SCHED_OTHER (chrt refused: %s)" % r.stderr.strip()


def subscriber_on_latency_policy(sset):
    """The State subscriber (the logger) plays the planner: on a vehicle it runs with a real-time
    policy too, or its own starvation would be measured as State gaps."""
    sset.subscriber_policy = fifo_all_threads(sset.procs["state_logger"])


def run_loaded(case, build, out, rate, domain):
    run_dir = os.path.join(out, case.name)
    os.makedirs(run_dir, exist_ok=True)
    duration = float(orchestra.manifest_value(case.dataset, "duration_s"))
    hog = Hog(run_dir, 6.0 + min(duration, case.end_s or duration) / rate + 60.0)
    try:
        if not hog.wait_busy():
            raise RuntimeError("the CPU hog did not start: " + hog.proc.tail())
        holder = {}

        def started(sset):
            subscriber_on_latency_policy(sset)
            holder["sset"] = sset
        res = tf.run_case(case, build, out, rate, domain, on_started=started)
        res["subscriber_policy"] = getattr(holder.get("sset"), "subscriber_policy", None)
    finally:
        hog.stop()
    res["hog_cores"] = hog.cores
    res["threads"] = thread_policies(run_dir)
    return res


def quiet_reference(build, dataset, out):
    """roamer_offline with the services' config on the same drive, LiDAR withheld 50-80 s."""
    off = os.path.join(out, "quiet_offline")
    argv = [os.path.join(build, "tools/offline/roamer_offline"), "--dataset", dataset, "--out", off,
            "--config-dir", os.path.join(SRC, "config"), "--dropout", "50", "80", "--quiet"]
    radar_log = os.path.join(dataset, "radar_velocity.log")
    if os.path.exists(radar_log):
        argv += ["--radar-log", radar_log]
    r = subprocess.run(argv, capture_output=True, text=True)
    if r.returncode:
        raise RuntimeError("roamer_offline failed: " + (r.stderr or r.stdout)[-400:])
    return off


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--datasets", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--only", default="")
    ap.add_argument("--overload-rate", type=float, default=4.0)
    a = ap.parse_args()
    a.build, a.datasets, a.out = (os.path.abspath(x) for x in (a.build, a.datasets, a.out))
    os.makedirs(a.out, exist_ok=True)
    default = os.path.join(a.datasets, "default_s1")
    tv = tf.truth_velocity(os.path.join(default, "truth_velocity.csv"))
    t0_data = float(orchestra.manifest_value(default, "t0_ns")) * 1e-9
    only = set(filter(None, a.only.split(",")))
    results, failures = [], []

    quiet_rmse = None
    if not only or "hog_1x" in only:
        off = quiet_reference(a.build, default, a.out)
        quiet_rmse = tf.velocity_rmse(off, tv, t0_data + 10, t0_data + 100, name="velocity.csv")

    def common(sset, arr, run_dir, t_from, t_to):
        gaps = state_gaps(arr, t_from, t_to)
        lag = smoother_lag(run_dir, t_from, t_to)
        return {"state_max_gap_s": tf.max_gap(arr, t_from, t_to),
                "state_gap_percentiles_ms": {k: v * 1e3 for k, v in percentiles(gaps).items()},
                "smoother_lag_percentiles_s": percentiles([x[1] for x in lag]),
                "smoother_lag_max_s": max((x[1] for x in lag), default=None)}

    def check_hog(sset, arr, status, ft, run_dir, t0):
        t_from, t_to = sset.h0 + 3 / sset.rate, sset.host_time_of(100.0)
        res = common(sset, arr, run_dir, t_from, t_to)
        t_kill = ft["kill:lidar_bridge"][0]
        det = tf.first_status(status, "lidar", 2, t_kill)
        res.update({"vel_fwd_rmse_mps": tf.velocity_rmse(run_dir, tv, t0 + 10, t0 + 100),
                    "vel_fwd_rmse_quiet_offline_mps": quiet_rmse,
                    "radar_dropout_declared": tf.first_status(status, "radar", 2, sset.h0) is not None,
                    "lidar_dropout_detect_s": det - t_kill if det else None})
        return res

    def check_overload(sset, arr, status, ft, run_dir, t0):
        t_from, t_to = sset.h0 + 3 / sset.rate, sset.host_time_of(60.0)
        res = common(sset, arr, run_dir, t_from, t_to)
        mask = sum(v for v in (state_flag("BEHIND"), state_flag("ESTIMATOR_DEGRADED")) if v)
        res["state_degradation_flag_mask"] = mask
        if mask:
            rows = tf.read_csv(os.path.join(run_dir, "dds_velocity.csv"))
            res["states_flagged_degraded_share"] = (sum(1 for r in rows if int(r["flags"]) & mask) / len(rows)
                                                    if rows else 0.0)
        res["radar_dropout_declared"] = tf.first_status(status, "radar", 2, sset.h0) is not None
        return res

    cases = [
        (tf.Case("hog_1x", default, [(50.0, "kill", "lidar_bridge"), (80.0, "start", "lidar_bridge")], check_hog,
                 end_s=100.0), 1.0),
        # Overloaded on purpose whatever the machine's speed: a node per IMU sample (the paper's
        # design, ~1x real time on one core here) replayed at 4x with the hog.
        (tf.Case("overload", default, [], check_overload, end_s=60.0,
                 smoother_sets=["smoother.node_policy=per_imu"]), a.overload_rate),
    ]
    for i, (c, rate) in enumerate(cases):
        if only and c.name not in only:
            continue
        print("[load] %s at %gx with a CPU hog on every core ..." % (c.name, rate), flush=True)
        t_case = time.time()
        try:
            r = run_loaded(c, a.build, a.out, rate, 185 + (os.getpid() + i) % 10)
        except Exception as e:  # noqa: BLE001 — report and continue with the next case
            failures.append("%s: %s" % (c.name, e))
            continue
        r["wall_s"] = time.time() - t_case
        results.append(r)
    with open(os.path.join(a.out, "load.json"), "w") as f:
        json.dump(results, f, indent=2)
    for r in results:
        print("\n%s (rate %gx, %d States, %.0f s wall)" % (r["name"], r["rate_factor"], r["states"], r["wall_s"]))
        for k in sorted(r):
            if k in ("name", "rate_factor", "states", "wall_s"):
                continue
            v = r[k]
            if isinstance(v, dict):
                v = ", ".join("%s %s" % (kk, ("%.3f" % vv) if isinstance(vv, float) else vv) for kk, vv in v.items())
            elif isinstance(v, float):
                v = "%.4f" % v
            print("  %-34s %s" % (k, v))
    for r in results:
        tf.chk(failures, r, "state_max_gap_s", lambda v: v is not None and v <= tf.STATE_NEVER_STOPS_S)
        if r["name"] == "hog_1x":
            bound = VEL_RMSE_FACTOR * quiet_rmse if quiet_rmse else None
            tf.chk(failures, r, "vel_fwd_rmse_mps", lambda v: v is not None and bound is not None and v <= bound)
            tf.chk(failures, r, "radar_dropout_declared", lambda v: v is False)
        if r["name"] == "overload":
            tf.chk(failures, r, "smoother_lag_max_s", lambda v: v is not None and v > OVERLOAD_BEHIND_S)
            if r.get("state_degradation_flag_mask"):
                tf.chk(failures, r, "states_flagged_degraded_share", lambda v: v is not None and v > 0.0)
        g = r.get("state_max_gap_s")
        if g is not None:
            print("%s: largest State gap %.1f ms (goal %.0f ms with real-time priorities: %s)" % (
                r["name"], g * 1e3, tf.STATE_GAP_GOAL_S * 1e3, "met" if g <= tf.STATE_GAP_GOAL_S else "NOT met"))
    print("\nload report: " + os.path.join(a.out, "load.json"))
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print("all load checks passed")


if __name__ == "__main__":
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    main()
