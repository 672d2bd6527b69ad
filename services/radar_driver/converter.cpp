#include "converter.h"

#include "roamer/service/service.h"

namespace roamer::radar_driver {

msg::RadarVelocity ToMsg(const RadarVelocityMeasurement& m, uint32_t seq, float processing_ms) {
  msg::RadarVelocity out;
  service::FillHeader(out.header(), m.stamp_ns, seq, "radar");
  out.azimuth_rad(m.azimuth_rad);
  out.elevation_rad(m.elevation_rad);
  out.radial_speed_mps(m.radial_speed_mps);
  out.forward_speed_mps(m.forward_speed_mps);
  out.doppler_bin(m.doppler_bin);
  out.votes(m.votes);
  out.pixels_with_detections(m.pixels_with_detections);
  out.valid(m.valid);
  out.reject_reason(static_cast<uint8_t>(m.reason));  // RADAR_* == RadarRejectReason values
  out.processing_time_ms(processing_ms);
  return out;
}

static_assert(msg::RADAR_OK == static_cast<uint8_t>(RadarRejectReason::kNone) &&
                  msg::RADAR_MALFORMED == static_cast<uint8_t>(RadarRejectReason::kMalformed) &&
                  msg::RADAR_OUT_OF_ORDER == static_cast<uint8_t>(RadarRejectReason::kOutOfOrder) &&
                  msg::RADAR_TOO_FEW_PIXELS ==
                      static_cast<uint8_t>(RadarRejectReason::kTooFewPixels) &&
                  msg::RADAR_NO_CONSENSUS == static_cast<uint8_t>(RadarRejectReason::kNoConsensus) &&
                  msg::RADAR_NO_DETECTIONS == static_cast<uint8_t>(RadarRejectReason::kNoDetections),
              "IDL reject codes must equal RadarRejectReason");

}  // namespace roamer::radar_driver
