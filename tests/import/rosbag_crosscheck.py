#!/usr/bin/python3
"""Cross-check with ROS's own ROS 1 bag library (Debian python3-rosbag, no ROS installation):
  1. rosbag reads the bag roamer_bag_export wrote (lz4 chunks): topics, types, md5sums, counts and
     every message decode with classes generated from the bag's own definitions;
  2. rosbag re-writes it with bz2 and with lz4 chunks (roslz4), and roamer_import of those files
     gives byte-identical data files to roamer_import of the original.
Exit 77 (skipped) when python3-rosbag is not installed.

usage: rosbag_crosscheck.py BIN_DIR SOURCE_DIR WORK_DIR
"""
import filecmp
import json
import os
import shutil
import subprocess
import sys

try:
    import rosbag
except ImportError:
    print("python3-rosbag not installed: skipped")
    sys.exit(77)

BIN, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
MD5 = {"sensor_msgs/Imu": "6a62c6daae103f4ff57a132d6f95cec2", "nav_msgs/Odometry": "cd5e73d190d741a2f92e81eda573aca7",
       "sensor_msgs/PointCloud2": "1158d486dd51d683ce2f1be655c3c181",
       "geometry_msgs/PoseStamped": "d3812c3cbc69362b77dc0b19b345f8f5",
       "geometry_msgs/TwistStamped": "98d34b0043a2093cf9d9345ab6eef12e"}


def run(*args):
    r = subprocess.run([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    if r.returncode != 0:
        sys.exit("FAILED: %s\n%s%s" % (" ".join(map(str, args)), r.stdout, r.stderr))
    return r.stdout


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    try:
        native = os.path.join(WORK, "native")
        run(os.path.join(BIN, "roamer_sim"), "--scenario", os.path.join(SRC, "tests/import/short_drive.yaml"),
            "--vehicle", os.path.join(SRC, "config/vehicle.yaml"), "--seed", "1", "--out", native)
        ours = os.path.join(WORK, "ours.bag")
        summary = json.loads(run(os.path.join(BIN, "roamer_bag_export"), "--dataset", native, "--out", ours,
                                 "--format", "ros1", "--compression", "lz4"))
        want = {"/imu": summary["imu"], "/lidar/odometry": summary["lidar_odometry"],
                "/radar/points": summary["radar_scans"], "/ground_truth/pose": summary["truth_poses"],
                "/ground_truth/twist": summary["truth_twists"]}
        with rosbag.Bag(ours) as b:
            info = b.get_type_and_topic_info()
            for topic, n in want.items():
                ti = info.topics[topic]
                assert ti.message_count == n, (topic, ti.message_count, n)
                assert info.msg_types[ti.msg_type] == MD5[ti.msg_type], (topic, ti.msg_type)
            copies = {c: os.path.join(WORK, "rosbag_%s.bag" % c) for c in ("bz2", "lz4")}
            outs = {c: rosbag.Bag(p, "w", compression=c) for c, p in copies.items()}
            n = 0
            for topic, msg, t in b.read_messages():
                for o in outs.values():
                    o.write(topic, msg, t)
                n += 1
            for o in outs.values():
                o.close()
        assert n == sum(want.values()), n
        print("rosbag read %d messages of the exported bag" % n)
        mapping = os.path.join(SRC, "config/import/roamer_sim.yaml")
        ref = os.path.join(WORK, "imported_ours")
        run(os.path.join(BIN, "roamer_import"), "--bag", ours, "--map", mapping, "--out", ref, "--quiet")
        files = ["imu_samples.log", "lidar_odometry.tum", "radar_points.csv", "truth.tum", "truth_velocity.csv"]
        for c, p in copies.items():
            out = os.path.join(WORK, "imported_" + c)
            run(os.path.join(BIN, "roamer_import"), "--bag", p, "--map", mapping, "--out", out, "--quiet")
            for f in files:
                if not filecmp.cmp(os.path.join(ref, f), os.path.join(out, f), shallow=False):
                    sys.exit("FAILED: %s differs between the import of our bag and of rosbag's %s copy" % (f, c))
            print("rosbag %s copy imports to identical files" % c)
    finally:
        shutil.rmtree(WORK, ignore_errors=True)


if __name__ == "__main__":
    main()
