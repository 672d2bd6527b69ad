#!/usr/bin/python3
"""Benchmark (not a test): IMU sample on host A -> State at a subscriber on host A, through the
smoother on host C, with the three hosts of test_multihost.py (network namespaces, one bridge).
Runs the default drive twice, once per participant profile:

  discovery_server  every service a client of the discovery servers on host C
  udp_iface         simple (multicast) discovery, UDPv4 on roam0 only

and prints p50/p90/p99/max of roamer_latency_probe (tools/demo/latency_probe.cpp) for each. The
first --skip seconds (discovery, initialisation) are not measured.

  bench_multihost_latency.py --build BUILD --dataset DIR --out DIR [--drive-s 60] [--rate 1]
"""
import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import test_multihost as mh  # noqa: E402


def run_profile(a, profile):
    hosts = mh.Hosts()
    mh.atexit.register(hosts.delete)
    mh.Hosts.delete_stale()
    hosts.create()
    run_dir = os.path.join(a.out, profile)
    mh.shutil.rmtree(run_dir, ignore_errors=True)
    sset = mh.MultiHostSet(hosts, profile, a.build, mh.SRC, a.dataset, run_dir, a.domain, rate=a.rate)
    probe = os.path.join(a.build, "tools/demo/roamer_latency_probe")
    try:
        if profile == "discovery_server":
            sset.start_discovery_servers()
        sset.start_all(extra_subscribers=[("latency_probe", "a", [probe, "--out", os.path.join(run_dir, "latency"),
                                                                  "--skip", str(8.0 + a.skip)])])
        mh.orchestra.sleep_until(sset.host_time_of(a.drive_s))
        for n in ("fusion_smoother", "radar_driver", "imu_can_reader", "lidar_bridge"):
            if not sset.procs[n].alive():
                raise RuntimeError("%s died: %s" % (n, sset.procs[n].tail()))
        sset.procs["latency_probe"].stop()
    finally:
        sset.stop_all()
        hosts.delete()
    with open(sset.log_path("latency_probe")) as f:
        line = [x for x in f if x.startswith("{")][-1]
    res = json.loads(line)
    res["profile"] = profile
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--drive-s", type=float, default=60.0)
    ap.add_argument("--skip", type=float, default=10.0, help="drive seconds not measured at the start")
    ap.add_argument("--rate", type=float, default=1.0)
    ap.add_argument("--domain", type=int, default=180 + os.getpid() % 40)
    a = ap.parse_args()
    a.build, a.dataset, a.out = (os.path.abspath(x) for x in (a.build, a.dataset, a.out))
    why = mh.netns_permitted() if os.geteuid() == 0 else "not root"
    if why:
        print("network namespaces not permitted here: " + why)
        sys.exit(mh.SKIP)
    os.makedirs(a.out, exist_ok=True)
    results = [run_profile(a, p) for p in ("discovery_server", "udp_iface")]
    with open(os.path.join(a.out, "latency.json"), "w") as f:
        json.dump(results, f, indent=2)
    print("%-18s %8s %9s %8s %8s %8s %8s" % ("profile", "states", "unmatched", "p50_ms", "p90_ms", "p99_ms", "max_ms"))
    for r in results:
        print("%-18s %8d %9d %8.3f %8.3f %8.3f %8.3f" % (r["profile"], r["states"], r["unmatched"], r["p50_ms"],
                                                         r["p90_ms"], r["p99_ms"], r["max_ms"]))


if __name__ == "__main__":
    main()
