"""Runs the ROAMER service set as separate processes on a private DDS domain, replays a simulated
drive through it in sync, injects process faults, and cleans up whatever happens.

Used by tools/demo/demo.py (the main job) and tests/integration/test_faults.py (the fault-injection
suite). Every process is started in its own process group with its log in the run folder, and is
killed (SIGCONT, SIGTERM, then SIGKILL) on exit, on an exception, and on SIGINT/SIGTERM of the
caller.

Replay clock: drive time d (seconds since the dataset's t0) is due at host time H0 + d / rate. All
replay sources get the same H0 (start_at_unix_s) and their own offset, so the IMU, radar and LiDAR
streams stay in step, and a service restarted at drive time d resumes at d in step with the others.
"""
import atexit
import os
import signal
import subprocess
import sys
import time

SERVICES = ["imu_can_reader", "radar_driver", "lidar_bridge", "fusion_smoother", "supervisor"]

_live = []


def _cleanup_all():
    for p in list(_live):
        p.stop()


atexit.register(_cleanup_all)


def _on_signal(signum, frame):
    _cleanup_all()
    sys.exit(128 + signum)


for _s in (signal.SIGINT, signal.SIGTERM):
    signal.signal(_s, _on_signal)


def manifest_value(dataset, key):
    """A scalar of a dataset's manifest.yaml (first line 'key: value' at any indent)."""
    with open(os.path.join(dataset, "manifest.yaml")) as f:
        for line in f:
            if line.strip().startswith(key + ":"):
                return line.split(":", 1)[1].strip()
    raise KeyError("%s: no '%s' in manifest.yaml" % (dataset, key))


class Proc:
    def __init__(self, name, argv, env, log_path):
        self.name, self.argv, self.log_path = name, argv, log_path
        self.log = open(log_path, "ab")
        self.log.write(("$ " + " ".join(argv) + "\n").encode())
        self.log.flush()
        self.p = subprocess.Popen(argv, env=env, stdout=self.log, stderr=subprocess.STDOUT,
                                  stdin=subprocess.DEVNULL, start_new_session=True)
        self.started = time.time()
        _live.append(self)

    def alive(self):
        return self.p.poll() is None

    def signal(self, sig):
        if self.alive():
            try:
                os.killpg(self.p.pid, sig)
            except ProcessLookupError:
                pass

    def stop(self, grace=5.0):
        if self.alive():
            self.signal(signal.SIGCONT)
            self.signal(signal.SIGTERM)
            try:
                self.p.wait(grace)
            except subprocess.TimeoutExpired:
                self.signal(signal.SIGKILL)
                self.p.wait(5)
        if self in _live:
            _live.remove(self)
        self.log.close() if not self.log.closed else None
        return self.p.returncode

    def wait(self, timeout):
        try:
            return self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def tail(self, n=20):
        try:
            with open(self.log_path, "rb") as f:
                return b"".join(f.readlines()[-n:]).decode(errors="replace")
        except OSError:
            return ""


class ServiceSet:
    """The five services plus loggers, on one domain, replaying one dataset."""

    def __init__(self, build, source_dir, dataset, run_dir, domain, rate=1.0, smoother_sets=(),
                 record_topics=None, security_dir=None):
        self.build, self.src, self.dataset, self.run_dir = build, source_dir, dataset, run_dir
        self.domain, self.rate = domain, float(rate)
        self.smoother_sets = list(smoother_sets)
        self.record_topics = record_topics
        os.makedirs(run_dir, exist_ok=True)
        self.env = dict(os.environ)
        self.env["ROAMER_DOMAIN_ID"] = str(domain)
        self.env["ROAMER_PROFILES"] = os.path.join(source_dir, "deploy/profiles/roamer_profiles.xml")
        # Secure profile (README "Security"): every service authenticates as itself (its name is its
        # identity), the loggers and the recorder as the recorder role.
        self.security_dir = security_dir
        if security_dir:
            self.env["ROAMER_DDS_PROFILE"] = "secure"
            self.env["ROAMER_SECURITY_DIR"] = security_dir
        else:
            self.env["ROAMER_DDS_PROFILE"] = "simple"
            for k in [k for k in self.env if k == "ROAMER_SECURITY_DIR" or k.startswith("ROAMER_SEC_")]:
                del self.env[k]
        self.recorder_env = dict(self.env)
        if security_dir:
            self.recorder_env["ROAMER_SEC_IDENTITY"] = "recorder"
        self.procs = {}
        self.h0 = None
        self.events = []  # (host_s, what)

    def binary(self, name):
        return os.path.join(self.build, "services", name, "roamer_" + name)

    def tool(self, rel):
        return os.path.join(self.build, rel)

    def config(self, name):
        return os.path.join(self.src, "config", name + ".yaml")

    def drive_time_now(self):
        return (time.time() - self.h0) * self.rate

    def host_time_of(self, d):
        return self.h0 + d / self.rate

    def _argv(self, name, offset_s=0.0):
        ds, r, h0 = self.dataset, self.rate, self.h0
        a = [self.binary(name), "--config", self.config(name), "--vehicle", os.path.join(ds, "vehicle.yaml")]
        s = []
        if name == "imu_can_reader":
            s = ["source=candump", "candump.path=" + os.path.join(ds, "imu.candump"), "candump.rate_factor=%g" % r,
                 "candump.start_offset_s=%g" % offset_s, "candump.start_at_unix_s=%.6f" % self.host_time_of(offset_s),
                 "candump.stop_at_end=true"]
        elif name == "radar_driver":
            # An imported recording has Doppler point-cloud scans, a simulated drive has beams.
            s = ["source.kind=" + self.radar_source_kind(), "source.dataset_dir=" + ds, "source.rate_factor=%g" % r,
                 "source.start_at_unix_s=%.6f" % self.host_time_of(offset_s), "source.start_offset_s=%g" % offset_s]
        elif name == "lidar_bridge":
            s = ["source.type=tum_file", "source.file.path=" + os.path.join(ds, "lidar_odometry.tum"),
                 "source.file.mode=rate", "source.file.rate_factor=%g" % r,
                 "source.file.start_offset_s=%g" % offset_s,
                 "source.file.start_at_unix_s=%.6f" % self.host_time_of(offset_s),
                 "source.file.output_latency_s=%g" % self.lidar_latency_s()]
        elif name == "fusion_smoother":
            s = list(self.smoother_sets)
        elif name == "supervisor":
            s = ["supervisor.replay_rate_factor=%g" % r]
        for kv in s:
            a += ["--set", kv]
        return a

    def radar_source_kind(self):
        try:
            origin = manifest_value(self.dataset, "origin").strip('"')
        except (OSError, KeyError):
            origin = "simulation"
        return "pointcloud" if origin == "import" else "simulation"

    def lidar_latency_s(self):
        try:
            return float(manifest_value(self.dataset, "latency_mean_s"))
        except (OSError, KeyError):
            return 0.0

    def log_path(self, name):
        return os.path.join(self.run_dir, name + ".log")

    def start(self, name, offset_s=0.0):
        self.procs[name] = Proc(name, self._argv(name, offset_s), self.env, self.log_path(name))
        self.events.append((time.time(), "start " + name))
        return self.procs[name]

    def start_all(self, lead_s=6.0):
        """Starts loggers and services; the replay begins lead_s seconds later (H0)."""
        self.h0 = time.time() + lead_s
        self.procs["state_logger"] = Proc("state_logger", [self.tool("tools/demo/roamer_state_logger"), "--prefix",
                                                           os.path.join(self.run_dir, "dds")], self.recorder_env,
                                          self.log_path("state_logger"))
        if self.record_topics:
            rec = self.tool("tools/record/roamer_record")
            self.procs["recorder"] = Proc("recorder", [rec, "--domain", str(self.domain), "--topics",
                                                       ",".join(self.record_topics), "--out",
                                                       os.path.join(self.run_dir, "recording.mcap")],
                                          self.recorder_env, self.log_path("recorder"))
        for name in ["supervisor", "fusion_smoother", "radar_driver", "lidar_bridge", "imu_can_reader"]:
            self.start(name)

    def kill(self, name, sig=signal.SIGKILL):
        self.procs[name].signal(sig)
        self.events.append((time.time(), "signal %d %s" % (sig, name)))
        if sig in (signal.SIGKILL, signal.SIGTERM):
            self.procs[name].wait(5)

    def check_alive(self, names):
        dead = [n for n in names if n in self.procs and not self.procs[n].alive()]
        return dead

    def stop_all(self):
        for name in list(self.procs):
            self.procs[name].stop()


def sleep_until(t):
    while True:
        dt = t - time.time()
        if dt <= 0:
            return
        time.sleep(min(dt, 0.05))
