#!/usr/bin/python3
"""Service replay of an imported recording: the short drive exported as a ROS 2 MCAP bag, imported
by roamer_import, and replayed through the five services as processes on a private DDS domain
(orchestra.ServiceSet: IMU/CAN reader on the importer's imu.candump, LiDAR bridge on
lidar_odometry.tum, radar driver with the point-cloud source on radar_points.csv). The State on the
bus is scored against the imported truth, and every service must have passed every sample of the
good data on (no drop counted). Processes are cleaned up also when a check fails.

usage: service_replay.py BUILD_DIR SOURCE_DIR WORK_DIR
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import time

BUILD, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(SRC, "tools/demo"))
import orchestra  # noqa: E402

RATE = 1.0
# Bounds on the State against the truth (SE(3)-aligned, roamer_eval). Measured on this replay:
# 0.0505 m and 0.0158 m/s (roamer_offline LRI radial on the same imported folder: 0.0507 m,
# 0.0164 m/s); about 3x, for scheduling on a loaded machine. A replay that loses the IMU clock
# mapping or the radar front-end is off by metres and m/s.
BOUND = {"ape_trans_rmse_m": 0.15, "vel_fwd_rmse_mps": 0.05}


def run(*args, timeout=300):
    r = subprocess.run([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=timeout)
    if r.returncode != 0:
        sys.exit("FAILED: %s\n%s%s" % (" ".join(map(str, args)), r.stdout, r.stderr))
    return r.stdout


def log_text(sset, name):
    with open(sset.log_path(name)) as f:
        return f.read()


def read_status(run_dir):
    path = os.path.join(run_dir, "dds_status.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    native, bag, ds = (os.path.join(WORK, n) for n in ("native", "drive.mcap", "imported"))
    run(os.path.join(BUILD, "tools/sim/roamer_sim"), "--scenario", os.path.join(SRC, "tests/import/short_drive.yaml"),
        "--vehicle", os.path.join(SRC, "config/vehicle.yaml"), "--seed", "1", "--out", native)
    run(os.path.join(BUILD, "tools/bag_export/roamer_bag_export"), "--dataset", native, "--out", bag, "--format", "mcap",
        "--compression", "lz4")
    summary = json.loads(run(os.path.join(BUILD, "tools/import/roamer_import"), "--bag", bag, "--map",
                             os.path.join(SRC, "config/import/roamer_sim.yaml"), "--out", ds, "--quiet"))
    assert summary["imu_dropped"] == 0 and summary["radar_points_dropped_non_finite"] == 0, summary
    assert os.path.exists(os.path.join(ds, "imu.candump")), "the import wrote no imu.candump"
    shutil.rmtree(native)

    domain = 150 + os.getpid() % 50
    run_dir = os.path.join(WORK, "run")
    sset = orchestra.ServiceSet(BUILD, SRC, ds, run_dir, domain, rate=RATE,
                                smoother_sets=["node.record_inputs=" + os.path.join(run_dir, "inputs.log")])
    duration = float(orchestra.manifest_value(ds, "duration_s"))
    sset.start_all()
    try:
        # The readers stop at the end of their files (stop_at_end); wait for the IMU reader's end
        # line, bounded by the drive's length plus a margin.
        deadline = sset.host_time_of(duration) + 20.0
        while "end of the CAN log" not in log_text(sset, "imu_can_reader"):
            dead = sset.check_alive(orchestra.SERVICES)
            if dead:
                sys.exit("FAILED: %s exited during the replay:\n%s" % (dead[0], sset.procs[dead[0]].tail()))
            if time.time() > deadline:
                sys.exit("FAILED: the IMU reader did not reach the end of imu.candump by drive end + 20 s")
            time.sleep(0.1)
        deadline = time.time() + 10.0
        while ("end of the pose file" not in log_text(sset, "lidar_bridge")
               or "source finished" not in log_text(sset, "radar_driver")):
            if time.time() > deadline:
                sys.exit("FAILED: LiDAR bridge or radar driver did not reach the end of its file")
            time.sleep(0.1)
        # Wait for the supervisor to report the LiDAR silent after the end of the files: the
        # dropout timeout after the last sample, time for the smoother to take its queued input
        # (the input-log counts below check that it took every sample).
        t_end = time.time()
        deadline = t_end + 10.0
        while not any(r["sensor"] == "lidar" and r["state"] == "2" and float(r["host_s"]) >= t_end
                      for r in read_status(run_dir)):
            if time.time() > deadline:
                sys.exit("FAILED: no LiDAR dropout status from the supervisor within 10 s of the end of the files")
            time.sleep(0.1)
    finally:
        sset.stop_all()

    stats = {k: float(orchestra.manifest_value(ds, k)) for k in ("imu_samples", "lidar_poses", "radar_scans")}
    imu_log, lidar_log, radar_log = (log_text(sset, n) for n in ("imu_can_reader", "lidar_bridge", "radar_driver"))
    m = re.search(r"end of the CAN log: (\d+) frames, (\d+) samples published, (\d+) bad lines", imu_log)
    ml = re.search(r"end of the pose file: (\d+) poses", lidar_log)
    mr = re.search(r"source finished after (\d+) scans", radar_log)
    if not (m and ml and mr):
        sys.exit("FAILED: a service's end-of-file line is missing; logs in " + run_dir)
    frames, published, bad = (int(x) for x in m.groups())
    print("IMU reader: %d frames, %d samples published of %d imported, %d bad lines" %
          (frames, published, stats["imu_samples"], bad))
    print("LiDAR bridge: %s poses of %d imported; radar driver: %s scans of %d imported" %
          (ml.group(1), stats["lidar_poses"], mr.group(1), stats["radar_scans"]))
    ok = (bad == 0 and published == stats["imu_samples"] and frames == 5 * stats["imu_samples"]
          and int(ml.group(1)) == stats["lidar_poses"] and int(mr.group(1)) == stats["radar_scans"])

    # What the smoother was fed (its input log): every IMU sample and every LiDAR step of the
    # recording, and radar speeds.
    fed = {}
    with open(os.path.join(run_dir, "inputs.log")) as f:
        for line in f:
            fed[line[:1]] = fed.get(line[:1], 0) + 1
    print("smoother fed: %d IMU samples, %d LiDAR steps, %d radar speeds" % (fed.get("I", 0), fed.get("L", 0), fed.get("R", 0)))

    ok = ok and (fed.get("I", 0) == stats["imu_samples"] and fed.get("L", 0) == stats["lidar_poses"] - 1
                 and fed.get("R", 0) >= stats["radar_scans"])

    js = os.path.join(run_dir, "eval.json")
    run(os.path.join(BUILD, "tools/eval/roamer_eval"), "--truth", os.path.join(ds, "truth.tum"), "--truth-vel",
        os.path.join(ds, "truth_velocity.csv"), "--est", os.path.join(run_dir, "dds.tum"), "--est-vel",
        os.path.join(run_dir, "dds_velocity.csv"), "--align", "se3", "--json", js)
    with open(js) as f:
        ev = json.load(f)
    for key, bound in BOUND.items():
        print("State vs truth: %-18s %.4f (bound %s)" % (key, ev[key], bound))
        if bound is not None and not ev[key] <= bound:
            ok = False
    if not ok:
        sys.exit("FAILED: see the figures above; logs in " + run_dir)
    shutil.rmtree(WORK, ignore_errors=True)


if __name__ == "__main__":
    main()
