#!/usr/bin/python3
"""DDS-Security start-up checks (README "Security", (e)): a service given a bad identity file exits
non-zero at start-up with one clear line naming the file and the reason, and is never "ready" (no
silent fallback to plain DDS). The positive control: the same service with its valid identity
becomes ready and stops cleanly on SIGTERM.

  test_security_startup.py --build BUILD --dataset DIR --out DIR
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROVISION = os.path.join(SRC, "tools/security/roamer_provision")
START_BOUND_S = 30.0


def provision(*args):
    subprocess.run([PROVISION] + list(args), check=True, stdout=subprocess.DEVNULL)


def start_service(build, dataset, env, log_path):
    """roamer_lidar_bridge until it exits or logs 'ready' (bounded); returns (exit code, was ready, log)."""
    argv = [os.path.join(build, "services/lidar_bridge/roamer_lidar_bridge"), "--config",
            os.path.join(SRC, "config/lidar_bridge.yaml"), "--vehicle", os.path.join(SRC, "config/vehicle.yaml"),
            "--set", "source.type=tum_file", "--set", "source.file.path=" + os.path.join(dataset, "lidar_odometry.tum")]
    with open(log_path, "wb") as log:
        p = subprocess.Popen(argv, env=env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             start_new_session=True)
        try:
            deadline = time.time() + START_BOUND_S
            while time.time() < deadline:
                if p.poll() is not None:
                    break
                with open(log_path, "rb") as f:
                    if b"INFO ready" in f.read():
                        break
                time.sleep(0.05)
            rc = p.poll()
            ready = rc is None
            if ready:
                os.killpg(p.pid, signal.SIGTERM)
                rc = p.wait(10)
        finally:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(5)
    with open(log_path, errors="replace") as f:
        return rc, ready, f.read()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--dataset", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    build, out = os.path.abspath(a.build), os.path.abspath(a.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    good, other = os.path.join(out, "pki"), os.path.join(out, "pki_other")
    provision("init", good)
    provision("init", other)
    expired = os.path.join(out, "pki_expired")
    shutil.copytree(good, expired)
    provision("issue", expired, "lidar_bridge", "--start", "20200101000000Z", "--end", "20200102000000Z")
    revoked = os.path.join(out, "pki_revoked")
    shutil.copytree(good, revoked)
    kept = os.path.join(out, "revoked_lidar_bridge")
    shutil.copytree(os.path.join(revoked, "lidar_bridge"), kept)
    provision("revoke", revoked, "lidar_bridge")
    loose = os.path.join(out, "pki_loose_key")
    shutil.copytree(good, loose)
    os.chmod(os.path.join(loose, "lidar_bridge/key.pem"), 0o644)

    base = {k: v for k, v in os.environ.items() if k != "ROAMER_SECURITY_DIR" and not k.startswith("ROAMER_SEC_")}
    base["ROAMER_PROFILES"] = os.path.join(SRC, "deploy/profiles/roamer_profiles.xml")
    base["ROAMER_DOMAIN_ID"] = str(190 + os.getpid() % 40)
    secure = dict(base, ROAMER_DDS_PROFILE="secure", ROAMER_SECURITY_DIR=good)
    lb = lambda d, f: os.path.join(d, "lidar_bridge", f)  # noqa: E731
    cases = [
        ("valid identity (control)", secure, None),
        ("expired certificate", dict(secure, ROAMER_SECURITY_DIR=expired), "certificate has expired"),
        ("certificate of another CA", dict(secure, ROAMER_SEC_CERT=lb(other, "cert.pem"), ROAMER_SEC_KEY=lb(other, "key.pem")),
         "not signed by the identity CA"),
        ("permissions signed by another CA", dict(secure, ROAMER_SEC_PERMISSIONS="file://" + lb(other, "permissions.p7s")),
         "is not signed by the permissions CA"),
        ("governance signed by another CA", dict(secure, ROAMER_SEC_GOVERNANCE=os.path.join(other, "governance.p7s")),
         "is not signed by the permissions CA"),
        ("key of another identity", dict(secure, ROAMER_SEC_KEY=os.path.join(good, "radar_driver/key.pem")),
         "does not belong to certificate"),
        ("permissions of another identity", dict(secure, ROAMER_SEC_PERMISSIONS=os.path.join(good, "fusion_smoother/permissions.p7s")),
         "security plugins refused identity"),
        ("missing private key", dict(secure, ROAMER_SEC_KEY=os.path.join(out, "nowhere/key.pem")), "cannot read private key"),
        ("key readable by others", dict(secure, ROAMER_SECURITY_DIR=loose), "accessible to group or others"),
        ("revoked certificate", dict(secure, ROAMER_SECURITY_DIR=revoked, ROAMER_SEC_CERT=os.path.join(kept, "cert.pem"),
                                     ROAMER_SEC_KEY=os.path.join(kept, "key.pem"),
                                     ROAMER_SEC_PERMISSIONS=os.path.join(kept, "permissions.p7s")), "certificate revoked"),
        ("secure profile without identity files", dict(base, ROAMER_DDS_PROFILE="secure"), "needs ROAMER_SECURITY_DIR"),
        ("identity files with the plain profile", dict(secure, ROAMER_DDS_PROFILE="simple"), "has no security plugins"),
        ("unknown DDS profile", dict(base, ROAMER_DDS_PROFILE="nosuch"), "no "),
    ]
    failures = 0
    for i, (name, env, expect) in enumerate(cases):
        rc, ready, log = start_service(build, os.path.abspath(a.dataset), env, os.path.join(out, "case%02d.log" % i))
        line = next((ln for ln in log.splitlines() if "start-up failed" in ln), "")
        if expect is None:
            ok = ready and rc == 0
            detail = "ready, exit %s on SIGTERM" % rc
        else:
            ok = (not ready) and rc not in (0, None) and expect in line
            detail = "exit %s%s: %s" % (rc, ", was ready" if ready else "", line.split("start-up failed: ")[-1] or log[-300:])
        print("%-4s %-40s %s" % ("ok" if ok else "FAIL", name, detail))
        failures += 0 if ok else 1
    if failures:
        print("%d case(s) failed; logs in %s" % (failures, out))
        return 1
    shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
