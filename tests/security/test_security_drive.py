#!/usr/bin/python3
"""DDS-Security with the real services (README "Security"): the five services, the state logger and
the recorder as processes on a private domain, the default drive replayed through them under the
plain profile and under the secure one with freshly provisioned identities.

  --part results: the whole drive, plain then secure, nothing else running:
  (a) the secure run gives the same results as the plain one (APE, RPE 10 m, velocity errors);
  --part attack: 45 s secure, 20 s plain (the controls):
  (b) a participant without a certificate, publishing fake LiDAR odometry and subscribing to the
      State through the whole secure run, matches no reader and no writer, receives nothing, and
      its marker never reaches a recording made with a valid identity;
  (c) identities with valid certificates but no permission to publish LidarOdometry (planner,
      recorder) are refused; the planner identity does receive the State (the positive control);
  (d) a loopback capture of the run's RTPS ports (tcpdump) holds no plaintext State: the CDR
      frame_id "world" that every State carries is absent under the secure profile and present
      thousands of times in the plain run's capture (the control that the search can find it).
Processes are always cleaned up (orchestra.py); the capture is removed when the test passes.

  test_security_drive.py --part results|attack --build BUILD --dataset DIR --out DIR [--rate R]
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SRC, "tools/demo"))
import orchestra  # noqa: E402

# The CDR string "world" (uint32 length 6 including the NUL, then the bytes): the frame_id of every
# State sample, so a plaintext State in a packet contains exactly these 10 bytes.
STATE_MARKER = b"\x06\x00\x00\x00world\x00"
INTRUDER_MARKER = b"intruder-9f3c"  # frame_id of the probe's fake scans (security_probe.cpp)
METRICS = ["rpe10_full_rmse", "ape_trans_rmse_m", "vel_fwd_rmse_mps", "vel_lat_rmse_mps", "vel_vert_rmse_mps"]
# (a): largest |secure - plain| accepted per metric. Two DDS runs of the same drive differ by the
# scheduling of the processes (which IMU samples a solve sees): five plain runs here gave RPE10
# 0.085-0.094, APE 0.75-0.87 m, forward velocity 0.067-0.083 m/s, lateral 0.026-0.032, vertical
# 0.041-0.043. The attack this guards against moved lateral velocity by 0.38 m/s and RPE10 by 0.37.
SAME_RESULT_BOUND = {"rpe10_full_rmse": 0.03, "ape_trans_rmse_m": 0.3, "vel_fwd_rmse_mps": 0.02,
                     "vel_lat_rmse_mps": 0.01, "vel_vert_rmse_mps": 0.02}
PLAIN_CONTROL_MIN_STATES = 1000
# The plain run's own figures on this drive are RPE10 0.093, lateral velocity 0.026 m/s; far above
# these the host starved the services of CPU and (a) compares two bad runs.
PLAIN_SANE = {"rpe10_full_rmse": 0.2, "vel_lat_rmse_mps": 0.06}


def rtps_ports(domain):
    """RTPS well-known port range of a domain (PB 7400, DG 250): every port the domain's participants use."""
    base = 7400 + 250 * domain
    return base, base + 249


class Capture:
    """tcpdump on loopback limited to the domain's ports; started before the run, waited for."""

    def __init__(self, path, domain, log):
        lo, hi = rtps_ports(domain)
        self.path = path
        self.err = open(log, "wb")
        self.p = subprocess.Popen(["tcpdump", "-i", "lo", "-U", "-n", "-w", path, "udp portrange %d-%d" % (lo, hi)],
                                  stdout=subprocess.DEVNULL, stderr=self.err, start_new_session=True)
        deadline = time.time() + 15
        while time.time() < deadline:
            with open(log, "rb") as f:
                if b"listening on" in f.read():
                    return
            if self.p.poll() is not None:
                break
            time.sleep(0.05)
        self.stop()
        raise RuntimeError("tcpdump did not start capturing: " + open(log, errors="replace").read())

    def stop(self):
        if self.p.poll() is None:
            os.killpg(self.p.pid, signal.SIGINT)
            try:
                self.p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait(5)
        self.err.close()


def last_json(path):
    with open(path, errors="replace") as f:
        lines = [ln for ln in f if ln.startswith("{")]
    return json.loads(lines[-1]) if lines else None


def probe(build, env, args, log, timeout=40):
    """One probe process run to its end (bounded); returns (exit code, JSON summary, output)."""
    argv = [os.path.join(build, "tests/security/roamer_security_probe")] + args
    r = subprocess.run(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout)
    out = r.stdout.decode(errors="replace")
    with open(log, "a") as f:
        f.write("$ " + " ".join(argv) + "\n" + out)
    js = [ln for ln in out.splitlines() if ln.startswith("{")]
    return r.returncode, (json.loads(js[-1]) if js else None), out


def unauthenticated_env(env):
    e = {k: v for k, v in env.items() if k != "ROAMER_SECURITY_DIR" and not k.startswith("ROAMER_SEC_")}
    e["ROAMER_DDS_PROFILE"] = "simple"
    return e


def evaluate(build, ds, run_dir):
    js = os.path.join(run_dir, "metrics.json")
    argv = [os.path.join(build, "tools/eval/roamer_eval"), "--truth", os.path.join(ds, "truth.tum"), "--truth-vel",
            os.path.join(ds, "truth_velocity.csv"), "--est", os.path.join(run_dir, "dds.tum"), "--est-vel",
            os.path.join(run_dir, "dds_velocity.csv"), "--json", js, "--align", "se3"]
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
    with open(js) as f:
        return json.load(f)


def drive(name, build, ds, out, domain, rate, security_dir, attack, end_s=None):
    """One replay; with `attack` the attacker, the probes and the capture run alongside."""
    run_dir = os.path.join(out, name)
    shutil.rmtree(run_dir, ignore_errors=True)
    sset = orchestra.ServiceSet(build, SRC, ds, run_dir, domain, rate=rate, record_topics=["roamer/lidar_odometry"],
                                security_dir=security_dir)
    duration = float(orchestra.manifest_value(ds, "duration_s"))
    res = {"name": name, "domain": domain, "rate_factor": rate}
    os.makedirs(run_dir, exist_ok=True)
    cap = Capture(os.path.join(run_dir, "loopback.pcap"), domain, os.path.join(run_dir, "tcpdump.log")) if attack else None
    plain_env = unauthenticated_env(sset.env)
    attacker = None
    probes_log = os.path.join(run_dir, "probes.log")
    try:
        # (b) the attacker: no certificate; it injects only into the secure run (in the plain run it
        # would change the results that (a) compares).
        args = [os.path.join(build, "tests/security/roamer_security_probe"), "--subscribe-state"]
        if security_dir:
            args.append("--publish-lidar")
        if attack:
            attacker = orchestra.Proc("attacker", args, plain_env, os.path.join(run_dir, "attacker.log"))
        sset.start_all()
        checked = not attack
        t_end = sset.host_time_of(min(duration, end_s or duration)) + 2.0
        while time.time() < t_end:
            time.sleep(0.1)
            dead = sset.check_alive(orchestra.SERVICES)
            if dead and time.time() < sset.host_time_of(min(duration, end_s or duration)) - 1.0:
                raise RuntimeError("%s exited during the run:\n%s" % (dead[0], sset.procs[dead[0]].tail()))
            if not checked and sset.drive_time_now() >= 12.0:
                checked = True
                if security_dir:
                    # (c) valid certificates, no permission to publish LidarOdometry.
                    for ident in ("planner", "recorder"):
                        rc, js, text = probe(build, sset.env, ["--identity", ident, "--publish-lidar", "--duration", "1"],
                                             probes_log)
                        res["refused_" + ident] = {"exit": rc, "refused": bool(js and js.get("refused"))}
                        res["refused_" + ident + "_message"] = next(
                            (ln for ln in text.splitlines() if ln.startswith("refused:")), "")
                    # Positive control: the planner may read the State.
                    rc, js, _ = probe(build, sset.env, ["--identity", "planner", "--subscribe-state", "--until-state",
                                                        "50", "--duration", "20"], probes_log)
                    res["planner_state_received"] = js.get("state_received", 0) if js else 0
                else:
                    # Control: without security an unauthenticated participant reads the State.
                    rc, js, _ = probe(build, plain_env, ["--subscribe-state", "--until-state", "50", "--duration",
                                                         "20"], probes_log)
                    res["unauthenticated_state_received"] = js.get("state_received", 0) if js else 0
    finally:
        if attacker:
            attacker.stop()
        sset.stop_all()
        if cap:
            cap.stop()
    if not attack:
        res["metrics"] = {k: evaluate(build, ds, run_dir).get(k) for k in METRICS}
        return res
    res["attacker"] = last_json(os.path.join(run_dir, "attacker.log"))
    with open(cap.path, "rb") as f:
        pcap = f.read()
    res["capture_bytes"] = len(pcap)
    res["capture_state_markers"] = pcap.count(STATE_MARKER)
    rec = os.path.join(run_dir, "recording.mcap")
    with open(rec, "rb") as f:
        mcap = f.read()
    res["recording_bytes"] = len(mcap)
    res["recording_intruder_markers"] = mcap.count(INTRUDER_MARKER)
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--rate", type=float, default=1.0, help="replay rate (1: real time)")
    ap.add_argument("--part", choices=["results", "attack"], required=True)
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    build, ds = os.path.abspath(a.build), os.path.abspath(a.dataset)
    os.makedirs(out, exist_ok=True)
    if shutil.which("tcpdump") is None:
        print("tcpdump not installed (tools/roamer deps)")
        return 1
    pki = os.path.join(out, "pki")
    shutil.rmtree(pki, ignore_errors=True)
    subprocess.run([os.path.join(SRC, "tools/security/roamer_provision"), "init", pki], check=True,
                   stdout=subprocess.DEVNULL)
    domain = 140 + os.getpid() % 40
    failures = []

    def check(ok, what):
        print("%-4s %s" % ("ok" if ok else "FAIL", what))
        if not ok:
            failures.append(what)

    report = {}
    if a.part == "results":
        plain = drive("plain", build, ds, out, domain, a.rate, None, attack=False)
        secure = drive("secure", build, ds, out, domain + 41, a.rate, pki, attack=False)
        report = {"plain": plain, "secure": secure}
        for k, bound in PLAIN_SANE.items():
            check(plain["metrics"][k] <= bound, "(a control) plain run %s %.4f <= %.2f (else the host starved it)" %
                  (k, plain["metrics"][k], bound))
        print("%-22s %10s %10s %10s" % ("metric", "plain", "secure", "bound"))
        for k in METRICS:
            p, s_ = plain["metrics"][k], secure["metrics"][k]
            print("%-22s %10.4f %10.4f %10.4f" % (k, p, s_, SAME_RESULT_BOUND[k]))
            check(abs(s_ - p) <= SAME_RESULT_BOUND[k], "(a) %s secure %.4f vs plain %.4f within %.3f" %
                  (k, s_, p, SAME_RESULT_BOUND[k]))
    else:
        plain = drive("plain_attack", build, ds, out, domain, a.rate, None, attack=True, end_s=20.0)
        secure = drive("secure_attack", build, ds, out, domain + 41, a.rate, pki, attack=True, end_s=45.0)
        report = {"plain": plain, "secure": secure}
        att = secure["attacker"] or {}
        check(att.get("lidar_written", 0) > 0, "(b) the unauthenticated probe published %s fake scans" %
              att.get("lidar_written"))
        check(att.get("lidar_matched_max", -1) == 0, "(b) its LiDAR writer matched %s readers" %
              att.get("lidar_matched_max"))
        check(att.get("state_matched_max", -1) == 0 and att.get("state_received", -1) == 0,
              "(b) its State reader matched %s writers and received %s samples" %
              (att.get("state_matched_max"), att.get("state_received")))
        check(secure["recording_bytes"] > 0 and secure["recording_intruder_markers"] == 0,
              "(b) fake scans in the secure recording of roamer/lidar_odometry: %d" %
              secure["recording_intruder_markers"])
        ctl = plain["attacker"] or {}
        check(plain.get("unauthenticated_state_received", 0) >= 50 and ctl.get("state_received", 0) > 0,
              "(b control) without security the same probes received %s and %s State samples" %
              (plain.get("unauthenticated_state_received"), ctl.get("state_received")))
        for ident in ("planner", "recorder"):
            r = secure.get("refused_" + ident, {})
            check(r.get("exit") == 3 and r.get("refused"), "(c) %s publishing LidarOdometry refused: %s" %
                  (ident, secure.get("refused_" + ident + "_message") or r))
        check(secure.get("planner_state_received", 0) >= 50,
              "(c control) the planner identity received %s State samples" % secure.get("planner_state_received"))
        check(secure["capture_bytes"] > 1000000 and secure["capture_state_markers"] == 0,
              "(d) plaintext State frame_id in the secure capture (%d bytes): %d" %
              (secure["capture_bytes"], secure["capture_state_markers"]))
        check(plain["capture_state_markers"] >= PLAIN_CONTROL_MIN_STATES,
              "(d control) plaintext State frame_id in the plain capture: %d" % plain["capture_state_markers"])
    with open(os.path.join(out, "security_%s.json" % a.part), "w") as f:
        json.dump(report, f, indent=2)
    if failures:
        print("%d check(s) failed; runs kept in %s" % (len(failures), out))
        return 1
    for r in (plain, secure):
        pcap = os.path.join(out, r["name"], "loopback.pcap")
        if os.path.exists(pcap):
            os.remove(pcap)
    print("all checks passed (report %s)" % os.path.join(out, "security_%s.json" % a.part))
    return 0


if __name__ == "__main__":
    sys.exit(main())
