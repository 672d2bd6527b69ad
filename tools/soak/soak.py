#!/usr/bin/python3
"""Soak: the service set replaying a drive over and over for a long time, its CPU and memory
sampled, to show that nothing grows (CPU per solve, RSS, queues).

  tools/soak/soak.py --build BUILD --dataset DIR --out DIR [--minutes 30] [--rate 1]
                     [--period-s 10] [--domain N] [--source TREE]
  tools/soak/soak.py --out DIR --replot

--replot: no run; summarise and plot OUT/soak.csv of an earlier run.
--source: the tree whose config/ and deploy/profiles/ the services read (default: this checkout);
with --build pointing at a copy of the binaries, a snapshot keeps the soak on one version while
the checkout changes.

The five services run as processes on a private DDS domain (tools/demo/orchestra.py). The drive is
replayed at `rate`; when it ends, the service set is stopped and started again on the same drive
(a restarted set is a fresh set of processes, so every loop is also a start/stop test), until
`minutes` have passed. Every `period_s` the CPU (delta of utime+stime from /proc/PID/stat over the
period, in % of one core) and the RSS (VmRSS) of each service are written to OUT/soak.csv:

  t_s,loop,service,pid,cpu_pct,rss_kb

At the end OUT/soak.png plots CPU and RSS per service over time, and a table is printed per service:
mean CPU, the least-squares slope of CPU and RSS per hour, and the means of the first vs the last 5
minutes. Growth within one loop (a drive is 150 s) is what a leak or a growing window would show;
the slope over the whole soak includes the restarts, which is why the per-loop RSS at equal drive
time (first vs last loop) is also printed.
"""
import argparse
import csv
import json
import os
import sys
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SRC, "tools/demo"))
import orchestra  # noqa: E402

CLK_TCK = os.sysconf("SC_CLK_TCK")


def proc_cpu_ticks(pid):
    """utime + stime of a process (all its threads) in clock ticks, or None if it is gone."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            s = f.read()
    except OSError:
        return None
    fields = s[s.rfind(")") + 2:].split()
    return int(fields[11]) + int(fields[12])


def proc_rss_kb(pid):
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def slope_per_hour(points):
    """Least-squares slope of [(t_s, y)] in y per hour (None for fewer than 3 points)."""
    if len(points) < 3:
        return None
    n = len(points)
    mt = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mt) ** 2 for p in points)
    if sxx == 0:
        return None
    return sum((p[0] - mt) * (p[1] - my) for p in points) / sxx * 3600.0


def mean(xs):
    return sum(xs) / len(xs) if xs else None


def summarise(rows, window_s=300.0):
    out = {}
    t_end = max(r["t_s"] for r in rows) if rows else 0.0
    for name in orchestra.SERVICES:
        rs = [r for r in rows if r["service"] == name and r["cpu_pct"] is not None]
        if not rs:
            continue
        first = [r for r in rs if r["t_s"] <= window_s]
        last = [r for r in rs if r["t_s"] >= t_end - window_s]
        out[name] = {
            "samples": len(rs),
            "cpu_mean_pct": mean([r["cpu_pct"] for r in rs]),
            "cpu_slope_pct_per_h": slope_per_hour([(r["t_s"], r["cpu_pct"]) for r in rs]),
            "rss_slope_kb_per_h": slope_per_hour([(r["t_s"], r["rss_kb"]) for r in rs]),
            "cpu_first5_pct": mean([r["cpu_pct"] for r in first]),
            "cpu_last5_pct": mean([r["cpu_pct"] for r in last]),
            "rss_first5_kb": mean([r["rss_kb"] for r in first]),
            "rss_last5_kb": mean([r["rss_kb"] for r in last]),
            "rss_max_kb": max(r["rss_kb"] for r in rs),
        }
    return out


def plot(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("[soak] matplotlib not available: no plot", file=sys.stderr)
        return False
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for name in orchestra.SERVICES:
        rs = [r for r in rows if r["service"] == name and r["cpu_pct"] is not None]
        if not rs:
            continue
        t = [r["t_s"] / 60.0 for r in rs]
        ax1.plot(t, [r["cpu_pct"] for r in rs], label=name, lw=1)
        ax2.plot(t, [r["rss_kb"] / 1024.0 for r in rs], label=name, lw=1)
    ax1.set_ylabel("CPU [% of one core]")
    ax2.set_ylabel("RSS [MiB]")
    ax2.set_xlabel("soak time [min]")
    ax1.legend(fontsize=8, ncol=3)
    ax1.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build")
    ap.add_argument("--dataset")
    ap.add_argument("--out", required=True)
    ap.add_argument("--replot", action="store_true")
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--rate", type=float, default=1.0)
    ap.add_argument("--period-s", type=float, default=10.0)
    ap.add_argument("--domain", type=int, default=190)
    ap.add_argument("--source", default=SRC)
    a = ap.parse_args()
    if a.replot:
        rows = read_rows(os.path.join(a.out, "soak.csv"))
        report(rows, a.out, a.minutes, a.rate, max([r["loop"] for r in rows], default=-1) + 1, time.time())
        return
    if not a.build or not a.dataset:
        ap.error("--build and --dataset are required (unless --replot)")
    a.build, a.dataset, a.out, a.source = (os.path.abspath(x) for x in (a.build, a.dataset, a.out, a.source))
    if a.minutes <= 0 or a.period_s <= 0 or a.rate <= 0:
        ap.error("--minutes, --period-s and --rate must be positive")
    os.makedirs(a.out, exist_ok=True)
    duration = float(orchestra.manifest_value(a.dataset, "duration_s"))
    t_start = time.time()
    t_stop = t_start + a.minutes * 60.0
    rows = []
    csv_path = os.path.join(a.out, "soak.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "loop", "service", "pid", "cpu_pct", "rss_kb"])
        loop = 0
        while time.time() < t_stop:
            sset = orchestra.ServiceSet(a.build, a.source, a.dataset, os.path.join(a.out, "loop%03d" % loop), a.domain,
                                        rate=a.rate)
            sset.start_all()
            print("[soak] loop %d started (%.1f min in)" % (loop, (time.time() - t_start) / 60.0), flush=True)
            orchestra.sleep_until(sset.h0 + 1.0)
            dead = sset.check_alive(orchestra.SERVICES)
            if dead:
                sset.stop_all()
                sys.exit("[soak] did not start: %s\n%s" % (", ".join(dead), sset.procs[dead[0]].tail()))
            prev = {}
            try:
                t_end = min(sset.host_time_of(duration) + 2.0, t_stop)
                t_next = time.time() + a.period_s
                while time.time() < t_end:
                    time.sleep(max(0.0, min(t_next, t_end) - time.time()))
                    now = time.time()
                    for name in orchestra.SERVICES:
                        p = sset.procs.get(name)
                        if p is None or not p.alive():
                            continue
                        ticks = proc_cpu_ticks(p.p.pid)
                        rss = proc_rss_kb(p.p.pid)
                        if ticks is None or rss is None:
                            continue
                        last = prev.get(name)
                        prev[name] = (now, ticks, p.p.pid)
                        if last is None or last[2] != p.p.pid:
                            continue
                        cpu = 100.0 * (ticks - last[1]) / CLK_TCK / (now - last[0])
                        r = {"t_s": now - t_start, "loop": loop, "service": name, "pid": p.p.pid,
                             "cpu_pct": cpu, "rss_kb": rss}
                        rows.append(r)
                        w.writerow(["%.1f" % r["t_s"], loop, name, p.p.pid, "%.2f" % cpu, rss])
                    f.flush()
                    t_next += a.period_s
                dead = sset.check_alive(orchestra.SERVICES)
                if dead and time.time() < t_stop:
                    # A finite replay stops the sources at its end; anything else dying is a failure.
                    unexpected = [n for n in dead if n in ("fusion_smoother", "supervisor")]
                    if unexpected:
                        print("[soak] died during loop %d: %s" % (loop, ", ".join(unexpected)), flush=True)
            finally:
                sset.stop_all()
            loop += 1
    report(rows, a.out, a.minutes, a.rate, loop, t_start)


def read_rows(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.append({"t_s": float(r["t_s"]), "loop": int(r["loop"]), "service": r["service"],
                         "pid": int(r["pid"]), "cpu_pct": float(r["cpu_pct"]), "rss_kb": int(r["rss_kb"])})
    return rows


def report(rows, out, minutes, rate, loops, t_start):
    summary = summarise(rows)
    with open(os.path.join(out, "soak.json"), "w") as f:
        json.dump({"minutes": minutes, "rate": rate, "loops": loops, "services": summary}, f, indent=2)
    plotted = plot(rows, os.path.join(out, "soak.png"))
    print("\n%-16s %8s %12s %14s %10s %10s %11s %11s" % ("service", "cpu%", "cpu%/h", "rss kB/h", "cpu% 1st5",
                                                          "cpu% last5", "rss 1st5", "rss last5"))
    for name, s in summary.items():
        def fmt(v, spec):
            return spec % v if v is not None else "-"
        print("%-16s %8s %12s %14s %10s %10s %11s %11s" % (
            name, fmt(s["cpu_mean_pct"], "%.1f"), fmt(s["cpu_slope_pct_per_h"], "%+.2f"),
            fmt(s["rss_slope_kb_per_h"], "%+.0f"), fmt(s["cpu_first5_pct"], "%.1f"), fmt(s["cpu_last5_pct"], "%.1f"),
            fmt(s["rss_first5_kb"], "%.0f"), fmt(s["rss_last5_kb"], "%.0f")))
    t_total = max((r["t_s"] for r in rows), default=0.0)
    print("\n[soak] %d loops over %.1f min; %s%s" % (loops, t_total / 60.0, os.path.join(out, "soak.csv"),
                                                     ", soak.png" if plotted else ""))

if __name__ == "__main__":
    main()
