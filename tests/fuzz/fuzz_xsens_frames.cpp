// libFuzzer target: Xsens frame decoding, grouping and clock mapping on arbitrary frame streams.
// Input bytes are read as a sequence of records
//   [selector][flags][len][stamp step (2 bytes)][payload (len bytes, clipped)]
// where the selector picks one of the configured ids (or a raw id) so that most frames reach the
// decoder. Invariants checked besides ASan/UBSan: published stamps strictly increase, values are
// finite and within the int16 range of their scale, counters are consistent.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "roamer/can/xsens_imu_pipeline.h"

using namespace roamer::can;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  XsensCanConfig cfg;
  cfg.temperature_id = (size > 0 && (data[0] & 1)) ? std::optional<uint32_t>(0x051) : std::nullopt;
  SensorClockParams clock;
  clock.check_samples = 4 + (size > 1 ? data[1] % 8 : 0);  // reach tracking with short inputs
  XsensImuPipeline pipeline(cfg, clock);
  const uint32_t ids[] = {cfg.sample_time_id,
                          cfg.group_counter_id,
                          cfg.status_word_id,
                          cfg.rate_of_turn_id,
                          cfg.acceleration_id,
                          0x051,
                          0x123};
  int64_t stamp_ns = 1'700'000'000'000'000'000LL;
  std::vector<ImuOutput> out;
  int64_t last_stamp = INT64_MIN;
  size_t i = 2;
  while (i + 5 <= size) {
    TimedFrame tf;
    tf.iface = "can0";
    const uint8_t sel = data[i];
    const uint8_t flags = data[i + 1];
    tf.frame.id = (sel < 224) ? ids[sel % 7] : (static_cast<uint32_t>(sel) << 3 | (flags & 7));
    tf.frame.extended = flags & 0x10;
    tf.frame.rtr = flags & 0x20;
    tf.frame.error = flags & 0x40;
    tf.frame.fd = flags & 0x80;
    tf.frame.len = data[i + 2] % 65;
    // Receive stamps advance by 0..65 ms, sometimes backwards (host clock steps).
    const int step = (data[i + 3] << 8 | data[i + 4]);
    stamp_ns += (flags & 0x08) ? -step * 1000LL : step * 1000LL;
    tf.stamp_ns = stamp_ns;
    i += 5;
    for (uint8_t k = 0; k < tf.frame.len && i < size; ++k) tf.frame.data[k] = data[i++];
    out.clear();
    pipeline.Push(tf, &out);
    for (const ImuOutput& o : out) {
      if (o.imu.stamp_ns <= last_stamp) std::abort();
      last_stamp = o.imu.stamp_ns;
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(o.imu.accel_mps2[a]) || !std::isfinite(o.imu.gyro_radps[a]))
          std::abort();
        if (std::abs(o.imu.accel_mps2[a]) > 32768 * cfg.accel_lsb_mps2) std::abort();
        if (std::abs(o.imu.gyro_radps[a]) > 32768 * cfg.gyro_lsb_radps) std::abort();
      }
    }
  }
  pipeline.Flush();
  const XsensCounters& c = pipeline.assembler_counters();
  if (c.samples * 5 > c.data_frames) std::abort();
  if (c.data_frames + c.unknown_id + c.non_data_frames != c.frames) std::abort();
  if (pipeline.counters().published > c.samples) std::abort();
  return 0;
}
