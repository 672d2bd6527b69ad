#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and checks what a vehicle computer receives.
set -euo pipefail
build=$1
prefix=$(mktemp -d /tmp/roamer_install.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 || { cat "$prefix.log"; exit 1; }
fail=0
need() { [[ -e "$prefix/$1" ]] || { echo "missing after install: $1"; fail=1; }; }
for s in radar_driver imu_can_reader lidar_bridge fusion_smoother supervisor ros2_state_mirror; do
  need "bin/roamer_$s"
  need "etc/roamer/$s.yaml"
  unit="roamer-${s//_/-}.service"
  need "lib/systemd/system/$unit"
  grep -q "^ExecStart=$prefix/bin/roamer_$s " "$prefix/lib/systemd/system/$unit" || { echo "$unit: ExecStart not in prefix"; fail=1; }
  grep -q "^Type=notify" "$prefix/lib/systemd/system/$unit" || { echo "$unit: not Type=notify"; fail=1; }
  grep -q "^WatchdogSec=" "$prefix/lib/systemd/system/$unit" || { echo "$unit: no WatchdogSec"; fail=1; }
  grep -q "^PartOf=roamer.target" "$prefix/lib/systemd/system/$unit" || { echo "$unit: not PartOf the target"; fail=1; }
  grep -q "^EnvironmentFile=-/etc/default/roamer" "$prefix/lib/systemd/system/$unit" || { echo "$unit: no /etc/default/roamer"; fail=1; }
  # Real time (README "Real time"): the unit grants what the config's service.realtime asks for.
  u="$prefix/lib/systemd/system/$unit"
  cfg="$prefix/etc/roamer/$s.yaml"
  grep -q "^CPUSchedulingPolicy=other" "$u" || { echo "$unit: no CPUSchedulingPolicy=other"; fail=1; }
  grep -q "^SystemCallFilter=.*sched_setaffinity" "$u" || { echo "$unit: ROAMER_CPU_AFFINITY needs sched_setaffinity"; fail=1; }
  want=$(sed -n 's/.*{policy: \(fifo\|rr\), priority: \([0-9]*\).*/\2/p' "$cfg" | sort -n | tail -1)
  if [[ -n $want ]]; then
    have=$(sed -n 's/^LimitRTPRIO=//p' "$u")
    [[ -n $have && $have -ge $want ]] || { echo "$unit: LimitRTPRIO '$have' below the config's priority $want"; fail=1; }
    grep -q "^RestrictRealtime=no" "$u" || { echo "$unit: real-time policy in the config but RestrictRealtime is not off"; fail=1; }
    grep -q "^SystemCallFilter=.*sched_setscheduler" "$u" || { echo "$unit: sched_setscheduler filtered"; fail=1; }
  else
    grep -q "^RestrictRealtime=yes" "$u" || { echo "$unit: no real-time policy in the config, yet RestrictRealtime is off"; fail=1; }
  fi
  if grep -q "^ *lock_memory: true" "$cfg"; then
    grep -q "^LimitMEMLOCK=infinity" "$u" || { echo "$unit: lock_memory without LimitMEMLOCK=infinity"; fail=1; }
  fi
done
need lib/systemd/system/roamer.target
need lib/systemd/system/roamer-shm-clean.service
need etc/roamer/vehicle.yaml
need share/roamer/profiles/roamer_profiles.xml
need share/roamer/profiles/participant_secure.xml
need lib/sysusers.d/roamer.conf
need bin/roamer_provision
for prof in simple discovery_server udp_iface; do need "share/roamer/profiles/participant_$prof.xml"; done
need share/roamer/roamer.env.example
# The discovery servers: fastdds discovery with ids 0 and 1, ordered before every service.
for u in roamer-discovery roamer-discovery-backup; do
  need "lib/systemd/system/$u.service"
  grep -q "^ExecStart=.*fastdds discovery -i [01] " "$prefix/lib/systemd/system/$u.service" || { echo "$u: not a fastdds discovery server"; fail=1; }
  for s in imu-can-reader radar-driver lidar-bridge fusion-smoother supervisor; do
    grep -q "^Before=.*roamer-$s.service" "$prefix/lib/systemd/system/$u.service" || { echo "$u: not ordered before roamer-$s"; fail=1; }
  done
done
need bin/roamer_topic
[[ $fail == 0 ]] || exit 1
if command -v systemd-analyze >/dev/null; then
  out=$(systemd-analyze verify "$prefix"/lib/systemd/system/roamer*.service "$prefix"/lib/systemd/system/roamer.target 2>&1) || { echo "$out"; exit 1; }
  if [[ -n "$out" ]]; then echo "systemd-analyze verify:"; echo "$out"; exit 1; fi
  echo "systemd-analyze verify: units OK"
else
  echo "systemd-analyze not installed: unit verification skipped"
fi
# Every installed service validates its installed config (--print-config exits 0).
for s in radar_driver imu_can_reader lidar_bridge fusion_smoother supervisor ros2_state_mirror; do
  ROAMER_PROFILES="$prefix/share/roamer/profiles/roamer_profiles.xml" \
    "$prefix/bin/roamer_$s" --config "$prefix/etc/roamer/$s.yaml" --print-config > /dev/null || { echo "roamer_$s rejects its installed config"; exit 1; }
done
echo "install OK: $prefix"
