#!/usr/bin/python3
"""Benchmark (never pass/fail): the IMU → State latency of the live service set, idle and under a
CPU hog on every core, and the CPU and RSS of each service, at 1x.

  tests/integration/bench_realtime.py --build BUILD --dataset DIR --out DIR [--drive-s 60]
                                      [--only idle,hog] [--domain N]

Per condition the five services replay the drive at 1x (tools/demo/orchestra.py) beside
roamer_latency_probe (another process on the same host). Latency = the State's arrival at the
probe − the publish_stamp_ns of the IMU sample it was propagated to: the IMU reader takes that
stamp right after it read and decoded the CAN frame, just before its DDS write, so the figure is
CAN frame decoded → State at a subscriber in another process, both ends CLOCK_REALTIME of one
host. The first 10 s (discovery, initialisation) are skipped. CPU per service: utime+stime over
the run from /proc/PID/stat (% of one core); RSS: VmRSS at the end. The probe runs at SCHED_FIFO 50
(all its threads, chrt -a) where permitted, as a planner would.

The radar driver synthesises its beams (simulation source): its CPU includes the synthesis, which
a vehicle's driver does not do; the line "live set without synthesis" subtracts nothing — it is
the sum of the other four services, and the radar driver is printed apart.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(SRC, "tools/soak"))
import soak  # noqa: E402  (the /proc samplers)
import test_load  # noqa: E402  (the hog)

orchestra = test_load.orchestra


def run(build, dataset, out, drive_s, domain, hog):
    run_dir = os.path.join(out, "hog" if hog else "idle")
    os.makedirs(run_dir, exist_ok=True)
    h = test_load.Hog(run_dir, drive_s + 60.0) if hog else None
    try:
        if h and not h.wait_busy():
            raise RuntimeError("hog did not start")
        sset = orchestra.ServiceSet(build, SRC, dataset, run_dir, domain, rate=1.0)
        sset.start_all()
        probe = orchestra.Proc("latency_probe", [os.path.join(build, "tools/demo/roamer_latency_probe"), "--out",
                                                 os.path.join(run_dir, "latency"), "--seconds", "%g" % (drive_s + 6.0),
                                                 "--skip", "16"], sset.env, os.path.join(run_dir, "latency_probe.log"))
        try:
            # The probe is the subscriber a planner would be: on a real-time policy too, or its own
            # starvation is measured (test_load.fifo_all_threads).
            probe_policy = test_load.fifo_all_threads(probe)
            orchestra.sleep_until(sset.h0)
            first = {n: (time.time(), soak.proc_cpu_ticks(p.p.pid)) for n, p in sset.procs.items()
                     if n in orchestra.SERVICES}
            orchestra.sleep_until(sset.host_time_of(drive_s))
            cpu, rss = {}, {}
            for n, p in sset.procs.items():
                if n not in first or first[n][1] is None:
                    continue
                ticks = soak.proc_cpu_ticks(p.p.pid)
                if ticks is None:
                    continue
                cpu[n] = 100.0 * (ticks - first[n][1]) / soak.CLK_TCK / (time.time() - first[n][0])
                rss[n] = soak.proc_rss_kb(p.p.pid)
            probe.wait(30)
        finally:
            probe.stop()
            sset.stop_all()
    finally:
        if h:
            h.stop()
    lat = None
    with open(os.path.join(run_dir, "latency_probe.log"), errors="replace") as f:
        for line in f:
            if line.startswith("{"):
                lat = json.loads(line)
    return {"condition": "hog" if hog else "idle", "latency": lat, "cpu_pct": cpu, "rss_kb": rss,
            "probe_policy": probe_policy, "load_average_1min_at_end": os.getloadavg()[0]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--drive-s", type=float, default=60.0)
    ap.add_argument("--only", default="idle,hog")
    ap.add_argument("--domain", type=int, default=196)
    a = ap.parse_args()
    a.build, a.dataset, a.out = (os.path.abspath(x) for x in (a.build, a.dataset, a.out))
    os.makedirs(a.out, exist_ok=True)
    results = [run(a.build, a.dataset, a.out, a.drive_s, a.domain + i, c == "hog")
               for i, c in enumerate(a.only.split(",")) if c in ("idle", "hog")]
    with open(os.path.join(a.out, "bench_realtime.json"), "w") as f:
        json.dump(results, f, indent=2)
    for r in results:
        lat = r["latency"] or {}
        print("%s: IMU→State latency p50 %s ms, p99 %s ms, max %s ms (%s States; probe %s; load average %.1f)" % (
            r["condition"], lat.get("p50_ms"), lat.get("p99_ms"), lat.get("max_ms"), lat.get("states"),
            r["probe_policy"], r["load_average_1min_at_end"]))
        for n in orchestra.SERVICES:
            if n in r["cpu_pct"]:
                print("  %-16s CPU %5.1f %%   RSS %6.1f MiB" % (n, r["cpu_pct"][n], (r["rss_kb"][n] or 0) / 1024.0))
        four = sum(v for n, v in r["cpu_pct"].items() if n != "radar_driver")
        print("  live set without the radar driver: %.1f %% of one core; radar driver (with beam synthesis) %.1f %%"
              % (four, r["cpu_pct"].get("radar_driver", float("nan"))))
    print("report: " + os.path.join(a.out, "bench_realtime.json"))


if __name__ == "__main__":
    main()
