#!/usr/bin/python3
"""Fault-injection suite: every service as its own process on a private DDS domain,
a simulated drive replayed through them in sync, and process faults injected:

  kill9_lidar   SIGKILL the LiDAR bridge at 50 s of drive time, restart it at 80 s (the paper's
                dropout as a process fault)
  freeze_lidar  SIGSTOP the bridge at 20 s, SIGCONT at 30 s (a frozen, not dead, process)
  kill_radar    SIGKILL the radar driver at 35 s, restart it at 45 s
  kill_smoother SIGKILL the smoother at speed (60 s) and restart it 0.5 s later (systemd's RestartSec)
  no_backup     SIGKILL the smoother AND the supervisor at 60 s (no state backup survives), restart
                both: the smoother initialises in motion from radar speeds
  degraded      the lidar_degraded scenario: odometry under-reports motion while still publishing

For each: time from the fault to SensorStatus dropout, the largest gap between State messages
(outside a smoother restart), the smoother restart's gap and recovery, velocity/pose errors through
and after the fault against the truth, and recovery to ok. Results go to a JSON report and a
printed table; processes are always cleaned up (orchestra.py), also when an assertion fails.

  test_faults.py --build BUILD --datasets DIR --out DIR [--rate R] [--only NAME,...]
"""
import argparse
import csv
import json
import math
import os
import signal
import subprocess
import sys
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SRC, "tools/demo"))
import orchestra  # noqa: E402

# The fault-tolerance goals and the bounds this suite asserts.
LIDAR_DETECT_GOAL_S = 0.3
STATE_GAP_GOAL_S = 0.010
SMOOTHER_RECOVERY_GOAL_S = 2.0
# Pass/fail bound on the largest State gap outside a smoother restart: the State never stops.
# The 10 ms goal is a timing figure (recorded and compared in the report, not a pass/fail test on a
# shared machine).
STATE_NEVER_STOPS_S = 0.5


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def truth_velocity(path):
    rows = read_csv(path)
    return [(float(r["t_s"]), float(r["vx_body"]), float(r["vy_body"])) for r in rows]


def nearest(series, t, start):
    """Index of the sample of `series` (sorted by time) nearest t, searching from `start`."""
    i = start
    while i + 1 < len(series) and series[i + 1][0] <= t:
        i += 1
    if i + 1 < len(series) and abs(series[i + 1][0] - t) < abs(series[i][0] - t):
        return i + 1
    return i


def velocity_rmse(run_dir, truth_vel, t_from, t_to, name="dds_velocity.csv"):
    """Forward-velocity RMSE of RUN_DIR/name (a service run's, or roamer_offline's velocity.csv)."""
    est = read_csv(os.path.join(run_dir, name))
    j, se, n = 0, 0.0, 0
    for r in est:
        t = float(r["t_s"])
        if t < t_from or t > t_to:
            continue
        j = nearest(truth_vel, t, j)
        if abs(truth_vel[j][0] - t) > 0.005:
            continue
        se += (float(r["v_fwd_mps"]) - truth_vel[j][1]) ** 2
        n += 1
    return math.sqrt(se / n) if n else None


def read_tum_poses(path):
    """[(t, (x, y, z), (qx, qy, qz, qw))] of a TUM file."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            out.append((v[0], tuple(v[1:4]), tuple(v[4:8])))
    return out


def quat_to_rot(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def pose_at(poses, t):
    """The pose nearest to t (within 10 ms) of a time-sorted list, or None."""
    if not poses:
        return None
    lo, hi = 0, len(poses) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if poses[mid][0] < t:
            lo = mid
        else:
            hi = mid
    j = lo if abs(poses[lo][0] - t) <= abs(poses[hi][0] - t) else hi
    return poses[j] if abs(poses[j][0] - t) < 0.01 else None


def drift_between(run_dir, truth_tum, t_a, t_b):
    """Position error at t_b after aligning the estimate's pose at t_a onto the truth's (what the
    estimate drifted over [t_a, t_b], e.g. through a LiDAR dropout), in metres."""
    est = read_tum_poses(os.path.join(run_dir, "dds.tum"))
    tru = read_tum_poses(truth_tum)
    ea, eb, ta, tb = pose_at(est, t_a), pose_at(est, t_b), pose_at(tru, t_a), pose_at(tru, t_b)
    if None in (ea, eb, ta, tb):
        return None
    Re, Rt = quat_to_rot(ea[2]), quat_to_rot(ta[2])
    d_est = [eb[1][i] - ea[1][i] for i in range(3)]
    body = [sum(Re[k][i] * d_est[k] for k in range(3)) for i in range(3)]   # Re^T d
    pred = [ta[1][i] + sum(Rt[i][k] * body[k] for k in range(3)) for i in range(3)]
    return math.dist(pred, tb[1])


class Case:
    def __init__(self, name, dataset, actions, checks, smoother_sets=(), end_s=None):
        self.name, self.dataset, self.actions, self.checks = name, dataset, actions, checks
        self.end_s = end_s  # drive time at which the case stops (None: the whole drive)
        self.smoother_sets = list(smoother_sets)


def run_case(case, build, out, rate, domain, on_started=None):
    """Runs one case; on_started(sset), if given, is called right after every process started."""
    run_dir = os.path.join(out, case.name)
    sset = orchestra.ServiceSet(build, SRC, case.dataset, run_dir, domain, rate=rate,
                                smoother_sets=[x.replace("RUN_DIR", run_dir) for x in case.smoother_sets])
    duration = float(orchestra.manifest_value(case.dataset, "duration_s"))
    t0_data = float(orchestra.manifest_value(case.dataset, "t0_ns")) * 1e-9
    sset.start_all()
    if on_started:
        on_started(sset)
    fault_times = {}
    pending = sorted(case.actions, key=lambda a: a[0])
    try:
        t_end = sset.host_time_of(min(duration, case.end_s or duration)) + 2.0
        while time.time() < t_end:
            time.sleep(0.02)
            while pending and sset.drive_time_now() >= pending[0][0]:
                d, what, name = pending.pop(0)
                if what == "kill":
                    sset.kill(name, signal.SIGKILL)
                elif what == "stop":
                    sset.kill(name, signal.SIGSTOP)
                elif what == "cont":
                    sset.kill(name, signal.SIGCONT)
                elif what == "start":
                    sset.start(name, offset_s=d)
                fault_times.setdefault(what + ":" + name, []).append(time.time())
            for n in ("fusion_smoother", "supervisor"):
                if n in sset.procs and not sset.procs[n].alive() and not any(
                        a[2] == n and a[1] == "kill" for a in case.actions):
                    raise RuntimeError("%s died: %s" % (n, sset.procs[n].tail()))
    finally:
        sset.stop_all()
    arrivals = [(float(r["host_s"]), float(r["stamp_s"]), int(r["mode"])) for r in
                read_csv(os.path.join(run_dir, "dds_arrivals.csv"))]
    status = read_csv(os.path.join(run_dir, "dds_status.csv"))
    res = {"name": case.name, "rate_factor": rate, "states": len(arrivals)}
    res.update(case.checks(sset, arrivals, status, fault_times, run_dir, t0_data))
    return res


def first_status(status, sensor, state, after):
    for r in status:
        if r["sensor"] == sensor and int(r["state"]) == state and float(r["host_s"]) >= after:
            return float(r["host_s"])
    return None


def max_gap(arrivals, t_from, t_to, exclude=None):
    g = 0.0
    for (a, _, _), (b, _, _) in zip(arrivals, arrivals[1:]):
        if a < t_from or b > t_to:
            continue
        if exclude and exclude[0] <= b and a <= exclude[1]:
            continue
        g = max(g, b - a)
    return g


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--datasets", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--rate", type=float, default=2.0)
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    default = os.path.join(a.datasets, "default_s1")
    degraded = os.path.join(a.datasets, "lidar_degraded_s1")
    tv = truth_velocity(os.path.join(default, "truth_velocity.csv"))

    def same_as_offline(run_dir):
        """Replays the service's input log through the offline runner: same inputs, same order,
        so every State the service published must be reproduced to the printed precision."""
        off = os.path.join(run_dir, "offline_replay")
        r = subprocess.run([os.path.join(a.build, "tools/offline/roamer_offline"), "--replay-inputs",
                            os.path.join(run_dir, "inputs.log"), "--out", off, "--config-dir",
                            os.path.join(SRC, "config"), "--quiet"], capture_output=True, text=True)
        if r.returncode:
            return None
        def lines(p):
            with open(p) as f:
                return {round(float(l.split()[0]), 6): l.split()[1:4] for l in f if not l.startswith("#")}
        # The smoothed node states: the 400 Hz output is propagated on the IMU thread, whose
        # base node depends on when a solve finished (timing), the smoothed states do not.
        svc, offl = lines(os.path.join(run_dir, "dds_smoothed.tum")), lines(os.path.join(off, "smoothed.tum"))
        common = set(svc) & set(offl)
        if not common:
            return None
        return sum(svc[k] == offl[k] for k in common) / len(common)

    def check_kill9(sset, arr, status, ft, run_dir, t0):
        t_kill, t_rest = ft["kill:lidar_bridge"][0], ft["start:lidar_bridge"][0]
        det = first_status(status, "lidar", 2, t_kill)
        ok = first_status(status, "lidar", 0, t_rest)
        return {"lidar_dropout_detect_s": det - t_kill if det else None,
                "lidar_recovered_s": ok - t_rest if ok else None,
                "state_max_gap_s": max_gap(arr, sset.h0 + 3 / sset.rate, t_rest + 20 / sset.rate),
                "vel_fwd_rmse_before_mps": velocity_rmse(run_dir, tv, t0 + 10, t0 + 50),
                "vel_fwd_rmse_during_mps": velocity_rmse(run_dir, tv, t0 + 50, t0 + 80),
                "vel_fwd_rmse_after_mps": velocity_rmse(run_dir, tv, t0 + 80, t0 + 100),
                "drift_50_80s_m": drift_between(run_dir, os.path.join(default, "truth.tum"), t0 + 50, t0 + 80),
                "drift_20_50s_m": drift_between(run_dir, os.path.join(default, "truth.tum"), t0 + 20, t0 + 50),
                "service_offline_identical_share": same_as_offline(run_dir)}

    def check_mixed(sset, arr, status, ft, run_dir, t0):
        t_stop, t_cont = ft["stop:lidar_bridge"][0], ft["cont:lidar_bridge"][0]
        t_rk, t_rs = ft["kill:radar_driver"][0], ft["start:radar_driver"][0]
        t_sk, t_ss = ft["kill:fusion_smoother"][0], ft["start:fusion_smoother"][0]
        det_l = first_status(status, "lidar", 2, t_stop)
        det_r = first_status(status, "radar", 2, t_rk)
        ok_l = first_status(status, "lidar", 0, t_cont)
        ok_r = first_status(status, "radar", 0, t_rs)
        # Smoother restart: the gap in State, and when states flow again in a fused mode.
        before = [x for x in arr if x[0] < t_sk + 0.05]
        after = [x for x in arr if x[0] > t_sk + 0.05 and x[2] >= 2]
        gap = after[0][0] - before[-1][0] if before and after else None
        recovery = after[0][0] - t_ss if after else None
        return {"lidar_freeze_detect_s": det_l - t_stop if det_l else None,
                "lidar_recovered_s": ok_l - t_cont if ok_l else None,
                "radar_dropout_detect_s": det_r - t_rk if det_r else None,
                "radar_recovered_s": ok_r - t_rs if ok_r else None,
                "state_max_gap_s": max_gap(arr, sset.h0 + 3 / sset.rate, t_sk - 0.05),
                "smoother_restart_gap_s": gap, "smoother_recovery_s": recovery,
                "vel_fwd_rmse_radar_out_mps": velocity_rmse(run_dir, tv, t0 + 35, t0 + 45),
                "vel_fwd_rmse_after_restart_mps": velocity_rmse(run_dir, tv, t0 + 62, t0 + 90)}

    def check_no_backup(sset, arr, status, ft, run_dir, t0):
        t_sk, t_ss = ft["kill:fusion_smoother"][0], ft["start:fusion_smoother"][0]
        after = [x for x in arr if x[0] > t_sk + 0.05 and x[2] >= 2]
        rows = read_csv(os.path.join(run_dir, "dds_velocity.csv"))
        late = [r for r in rows if float(r["t_s"]) > t0 + 61.0]
        flagged = sum(1 for r in late if int(r["flags"]) & 64)
        return {"smoother_recovery_s": after[0][0] - t_ss if after else None,
                "in_motion_init_share_after": flagged / len(late) if late else None,
                "vel_fwd_rmse_after_restart_mps": velocity_rmse(run_dir, tv, t0 + 62, t0 + 75)}

    def check_degraded(sset, arr, status, ft, run_dir, t0):
        deg = first_status(status, "lidar", 1, sset.h0)
        return {"lidar_degraded_flagged": deg is not None,
                "lidar_degraded_at_drive_s": (deg - sset.h0) * sset.rate if deg else None,
                "state_max_gap_s": max_gap(arr, sset.h0 + 3 / sset.rate, 1e18)}

    cases = [
        Case("kill9_lidar", default, [(50.0, "kill", "lidar_bridge"), (80.0, "start", "lidar_bridge")], check_kill9,
             smoother_sets=["node.record_inputs=RUN_DIR/inputs.log"], end_s=100.0),
        Case("mixed", default, [(20.0, "stop", "lidar_bridge"), (30.0, "cont", "lidar_bridge"),
                                (35.0, "kill", "radar_driver"), (45.0, "start", "radar_driver"),
                                (60.0, "kill", "fusion_smoother"), (60.0 + 0.5 * a.rate, "start", "fusion_smoother")],
             check_mixed, end_s=80.0),
        Case("no_backup", default, [(60.0, "kill", "supervisor"), (60.0, "kill", "fusion_smoother"),
                                    (60.0 + 0.5 * a.rate, "start", "supervisor"),
                                    (60.0 + 0.5 * a.rate, "start", "fusion_smoother")],
             check_no_backup, end_s=75.0),
    ]
    if os.path.exists(degraded):
        cases.append(Case("degraded", degraded, [], check_degraded, end_s=75.0))
    only = set(filter(None, a.only.split(",")))
    results, failures = [], []
    for i, c in enumerate(cases):
        if only and c.name not in only:
            continue
        print("[faults] %s ..." % c.name, flush=True)
        try:
            r = run_case(c, a.build, a.out, a.rate, 140 + (os.getpid() + i) % 40)
        except Exception as e:  # noqa: BLE001 — report and continue with the next case
            failures.append("%s: %s" % (c.name, e))
            continue
        results.append(r)
    with open(os.path.join(a.out, "faults.json"), "w") as f:
        json.dump(results, f, indent=2)
    keys = sorted({k for r in results for k in r if k not in ("name",)})
    print("\n%-14s" % "case" + "".join("%-26s" % k for k in ["metric", "value"]))
    for r in results:
        for k in keys:
            if k in r:
                v = r[k]
                print("%-14s%-32s%s" % (r["name"], k, ("%.3f" % v) if isinstance(v, float) else v))
    # Assertions (the goals above).
    for r in results:
        if r["name"] == "kill9_lidar":
            chk(failures, r, "lidar_dropout_detect_s", lambda v: v is not None and v <= LIDAR_DETECT_GOAL_S)
            chk(failures, r, "state_max_gap_s", lambda v: v is not None and v <= STATE_NEVER_STOPS_S)
            chk(failures, r, "lidar_recovered_s", lambda v: v is not None and v <= 3.0)
            chk(failures, r, "vel_fwd_rmse_during_mps", lambda v: v is not None and v <= 0.5)
            chk(failures, r, "service_offline_identical_share", lambda v: v is not None and v == 1.0)
        if r["name"] == "mixed":
            chk(failures, r, "lidar_freeze_detect_s", lambda v: v is not None and v <= LIDAR_DETECT_GOAL_S)
            chk(failures, r, "radar_dropout_detect_s", lambda v: v is not None and v <= 0.5)
            chk(failures, r, "state_max_gap_s", lambda v: v is not None and v <= STATE_NEVER_STOPS_S)
            chk(failures, r, "smoother_recovery_s", lambda v: v is not None and v <= SMOOTHER_RECOVERY_GOAL_S)
            # Restart in motion: the smoother comes back from the supervisor's state backup and
            # tracks (this was a known defect until the gauge anchor, smoother.h: 1.27 m/s then).
            chk(failures, r, "vel_fwd_rmse_after_restart_mps", lambda v: v is not None and v <= 0.5)
        if r["name"] == "no_backup":
            # Recovery includes the 0.6 s radar window of the in-motion initialisation.
            chk(failures, r, "smoother_recovery_s", lambda v: v is not None and v <= SMOOTHER_RECOVERY_GOAL_S)
            chk(failures, r, "in_motion_init_share_after", lambda v: v is not None and v > 0.9)
            chk(failures, r, "vel_fwd_rmse_after_restart_mps", lambda v: v is not None and v <= 0.5)
        if r["name"] == "degraded":
            chk(failures, r, "lidar_degraded_flagged", lambda v: v is True)
    for r in results:
        g = r.get("state_max_gap_s")
        if g is not None:
            print("%s: largest State gap %.1f ms (goal %.0f ms: %s)" % (r["name"], g * 1e3, STATE_GAP_GOAL_S * 1e3,
                                                                        "met" if g <= STATE_GAP_GOAL_S else "NOT met"))
    print("\nfaults report: " + os.path.join(a.out, "faults.json"))
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print("all fault-injection checks passed")


def chk(failures, r, key, pred):
    if not pred(r.get(key)):
        failures.append("%s: %s = %s" % (r["name"], key, r.get(key)))


if __name__ == "__main__":
    main()
