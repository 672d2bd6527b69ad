#include "roamer/can/xsens.h"

#include "roamer/can/param_tables.h"

#include <cmath>
#include <map>
#include <string>

namespace roamer::can {
namespace {

int16_t Quantise(double value, double lsb) {
  if (!std::isfinite(value)) return std::isnan(value) ? 0 : (value > 0 ? 32767 : -32768);
  const double q = std::round(value / lsb);
  if (q >= 32767.0) return 32767;
  if (q <= -32768.0) return -32768;
  return static_cast<int16_t>(q);
}

void PutU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v >> 8);
  p[1] = static_cast<uint8_t>(v);
}
void PutU32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>(v >> 16);
  p[2] = static_cast<uint8_t>(v >> 8);
  p[3] = static_cast<uint8_t>(v);
}
uint16_t GetU16(const uint8_t* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }
int16_t GetI16(const uint8_t* p) { return static_cast<int16_t>(GetU16(p)); }
uint32_t GetU32(const uint8_t* p) {
  return (static_cast<uint32_t>(p[0]) << 24) | (static_cast<uint32_t>(p[1]) << 16) |
         (static_cast<uint32_t>(p[2]) << 8) | static_cast<uint32_t>(p[3]);
}

CanFrame MakeFrame(uint32_t id, const XsensCanConfig& cfg, uint8_t len) {
  CanFrame f;
  f.id = id;
  f.extended = cfg.extended_id;
  f.len = len;
  return f;
}

CanFrame Vec3Frame(uint32_t id, const XsensCanConfig& cfg, const Vec3& v, double lsb) {
  CanFrame f = MakeFrame(id, cfg, 6);
  for (int i = 0; i < 3; ++i) PutU16(f.data + 2 * i, static_cast<uint16_t>(Quantise(v[i], lsb)));
  return f;
}

Vec3 GetVec3(const uint8_t* p, double lsb) {
  return Vec3(GetI16(p) * lsb, GetI16(p + 2) * lsb, GetI16(p + 4) * lsb);
}

}  // namespace

Status XsensCanConfig::Validate() const {
  if (Status st = CheckRanges(XsensCanParamTable(), *this); !st) return st;
  const uint32_t max_id = extended_id ? kMaxExtendedId : kMaxStandardId;
  const char* id_kind = extended_id ? "29-bit" : "11-bit";
  std::map<uint32_t, const char*> seen;
  auto check_id = [&](const char* key, uint32_t id) -> Status {
    if (id > max_id)
      return Status::Error(std::string(key) + ": " + CanIdCodec::Format(id) + " exceeds the " + id_kind + " id range");
    const auto [it, inserted] = seen.emplace(id, key);
    if (!inserted) {
      return Status::Error(std::string(key) + ": " + CanIdCodec::Format(id) + " is also " + it->second +
                           " (each message needs its own id)");
    }
    return Status::Ok();
  };
  for (auto [key, id] : {std::pair<const char*, uint32_t>{"ids.sample_time", sample_time_id},
                         {"ids.group_counter", group_counter_id},
                         {"ids.status_word", status_word_id},
                         {"ids.rate_of_turn", rate_of_turn_id},
                         {"ids.acceleration", acceleration_id}}) {
    if (Status st = check_id(key, id); !st) return st;
  }
  for (auto [key, id] : {std::pair<const char*, std::optional<uint32_t>>{"ids.delta_v", delta_v_id},
                         {"ids.delta_q", delta_q_id},
                         {"ids.free_acceleration", free_acceleration_id},
                         {"ids.temperature", temperature_id}}) {
    if (id) {
      if (Status st = check_id(key, *id); !st) return st;
    }
  }
  // A tick longer than the sample period cannot time samples.
  if (sample_time_tick_s * output_rate_hz > 1.0) {
    return Status::Error("sample_time_tick_s: longer than one output period (1/output_rate_hz)");
  }
  return Status::Ok();
}

std::vector<CanFrame> EncodeXsensSample(const XsensSample& s, const XsensCanConfig& cfg) {
  std::vector<CanFrame> out;
  out.reserve(9);
  CanFrame t = MakeFrame(cfg.sample_time_id, cfg, 4);
  PutU32(t.data, s.sample_time_ticks);
  out.push_back(t);
  CanFrame g = MakeFrame(cfg.group_counter_id, cfg, 2);
  PutU16(g.data, s.group_counter);
  out.push_back(g);
  CanFrame w = MakeFrame(cfg.status_word_id, cfg, 4);
  PutU32(w.data, s.status);
  out.push_back(w);
  out.push_back(Vec3Frame(cfg.rate_of_turn_id, cfg, s.gyro_radps, cfg.gyro_lsb_radps));
  out.push_back(Vec3Frame(cfg.acceleration_id, cfg, s.accel_mps2, cfg.accel_lsb_mps2));
  if (cfg.delta_v_id && s.delta_v_mps) {
    out.push_back(Vec3Frame(*cfg.delta_v_id, cfg, *s.delta_v_mps, cfg.delta_v_lsb_mps));
  }
  if (cfg.delta_q_id && s.delta_q_wxyz) {
    CanFrame q = MakeFrame(*cfg.delta_q_id, cfg, 8);
    for (int i = 0; i < 4; ++i) {
      PutU16(q.data + 2 * i,
             static_cast<uint16_t>(Quantise((*s.delta_q_wxyz)[i], cfg.delta_q_lsb)));
    }
    out.push_back(q);
  }
  if (cfg.free_acceleration_id && s.free_accel_mps2) {
    out.push_back(
        Vec3Frame(*cfg.free_acceleration_id, cfg, *s.free_accel_mps2, cfg.free_accel_lsb_mps2));
  }
  if (cfg.temperature_id && s.temperature_degc) {
    CanFrame c = MakeFrame(*cfg.temperature_id, cfg, 2);
    PutU16(c.data, static_cast<uint16_t>(Quantise(*s.temperature_degc, cfg.temperature_lsb_degc)));
    out.push_back(c);
  }
  return out;
}

const char* ToString(XsensMessage m) {
  switch (m) {
    case XsensMessage::kSampleTime:
      return "SampleTime";
    case XsensMessage::kGroupCounter:
      return "GroupCounter";
    case XsensMessage::kStatusWord:
      return "StatusWord";
    case XsensMessage::kRateOfTurn:
      return "RateOfTurn";
    case XsensMessage::kAcceleration:
      return "Acceleration";
    case XsensMessage::kDeltaV:
      return "DeltaV";
    case XsensMessage::kDeltaQ:
      return "DeltaQ";
    case XsensMessage::kFreeAcceleration:
      return "FreeAcceleration";
    case XsensMessage::kTemperature:
      return "Temperature";
    case XsensMessage::kUnknown:
      break;
  }
  return "Unknown";
}

XsensMessage ClassifyXsensFrame(const CanFrame& f, const XsensCanConfig& cfg) {
  if (f.error || f.rtr || f.fd || f.extended != cfg.extended_id) return XsensMessage::kUnknown;
  if (f.id == cfg.sample_time_id) return XsensMessage::kSampleTime;
  if (f.id == cfg.group_counter_id) return XsensMessage::kGroupCounter;
  if (f.id == cfg.status_word_id) return XsensMessage::kStatusWord;
  if (f.id == cfg.rate_of_turn_id) return XsensMessage::kRateOfTurn;
  if (f.id == cfg.acceleration_id) return XsensMessage::kAcceleration;
  if (cfg.delta_v_id && f.id == *cfg.delta_v_id) return XsensMessage::kDeltaV;
  if (cfg.delta_q_id && f.id == *cfg.delta_q_id) return XsensMessage::kDeltaQ;
  if (cfg.free_acceleration_id && f.id == *cfg.free_acceleration_id) {
    return XsensMessage::kFreeAcceleration;
  }
  if (cfg.temperature_id && f.id == *cfg.temperature_id) return XsensMessage::kTemperature;
  return XsensMessage::kUnknown;
}

uint8_t XsensMessageLength(XsensMessage m) {
  switch (m) {
    case XsensMessage::kSampleTime:
      return 4;
    case XsensMessage::kGroupCounter:
      return 2;
    case XsensMessage::kStatusWord:
      return 4;
    case XsensMessage::kRateOfTurn:
      return 6;
    case XsensMessage::kAcceleration:
      return 6;
    case XsensMessage::kDeltaV:
      return 6;
    case XsensMessage::kDeltaQ:
      return 8;
    case XsensMessage::kFreeAcceleration:
      return 6;
    case XsensMessage::kTemperature:
      return 2;
    case XsensMessage::kUnknown:
      break;
  }
  return 0;
}

Status DecodeXsensFrame(const CanFrame& f, XsensMessage m, const XsensCanConfig& cfg,
                        XsensSample* s) {
  const uint8_t want = XsensMessageLength(m);
  if (want == 0) return Status::Error("not an Xsens message");
  if (f.len != want) {
    return Status::Error(std::string(ToString(m)) + ": DLC " + std::to_string(f.len) +
                         ", expected " + std::to_string(want));
  }
  const uint8_t* p = f.data;
  switch (m) {
    case XsensMessage::kSampleTime:
      s->sample_time_ticks = GetU32(p);
      break;
    case XsensMessage::kGroupCounter:
      s->group_counter = GetU16(p);
      break;
    case XsensMessage::kStatusWord:
      s->status = GetU32(p);
      break;
    case XsensMessage::kRateOfTurn:
      s->gyro_radps = GetVec3(p, cfg.gyro_lsb_radps);
      break;
    case XsensMessage::kAcceleration:
      s->accel_mps2 = GetVec3(p, cfg.accel_lsb_mps2);
      break;
    case XsensMessage::kDeltaV:
      s->delta_v_mps = GetVec3(p, cfg.delta_v_lsb_mps);
      break;
    case XsensMessage::kDeltaQ:
      s->delta_q_wxyz =
          Eigen::Vector4d(GetI16(p) * cfg.delta_q_lsb, GetI16(p + 2) * cfg.delta_q_lsb,
                          GetI16(p + 4) * cfg.delta_q_lsb, GetI16(p + 6) * cfg.delta_q_lsb);
      break;
    case XsensMessage::kFreeAcceleration:
      s->free_accel_mps2 = GetVec3(p, cfg.free_accel_lsb_mps2);
      break;
    case XsensMessage::kTemperature:
      s->temperature_degc = GetI16(p) * cfg.temperature_lsb_degc;
      break;
    case XsensMessage::kUnknown:
      break;
  }
  return Status::Ok();
}

}  // namespace roamer::can
