#include "roamer/can/xsens_assembler.h"

#include <cstring>

namespace roamer::can {

XsensAssembler::XsensAssembler(const XsensCanConfig& cfg) : cfg_(cfg) {
  required_mask_ = Bit(XsensMessage::kSampleTime) | Bit(XsensMessage::kGroupCounter) |
                   Bit(XsensMessage::kStatusWord) | Bit(XsensMessage::kRateOfTurn) |
                   Bit(XsensMessage::kAcceleration);
  if (cfg_.delta_v_id) required_mask_ |= Bit(XsensMessage::kDeltaV);
  if (cfg_.delta_q_id) required_mask_ |= Bit(XsensMessage::kDeltaQ);
  if (cfg_.free_acceleration_id) required_mask_ |= Bit(XsensMessage::kFreeAcceleration);
  if (cfg_.temperature_id) required_mask_ |= Bit(XsensMessage::kTemperature);
}

void XsensAssembler::CloseGroup() {
  if (!open_) return;
  if (!emitted_) {
    ++dropped_since_emit_;
    if (conflicted_) {
      ++counters_.conflicted_samples;
    } else {
      ++counters_.incomplete_samples;
    }
    for (unsigned m = 0; m < counters_.missing_by_message.size(); ++m) {
      if ((required_mask_ & (1u << m)) && !(have_mask_ & (1u << m))) {
        ++counters_.missing_by_message[m];
      }
    }
  }
  open_ = false;
}

void XsensAssembler::Flush() { CloseGroup(); }

std::optional<AssembledSample> XsensAssembler::Push(const TimedFrame& tf) {
  ++counters_.frames;
  const CanFrame& f = tf.frame;
  if (f.error || f.rtr || f.fd) {
    ++counters_.non_data_frames;
    return std::nullopt;
  }
  const XsensMessage m = ClassifyXsensFrame(f, cfg_);
  if (m == XsensMessage::kUnknown) {
    ++counters_.unknown_id;
    return std::nullopt;
  }
  ++counters_.data_frames;
  XsensSample decoded;
  if (!DecodeXsensFrame(f, m, cfg_, &decoded).ok) {
    ++counters_.wrong_dlc;
    return std::nullopt;
  }
  const unsigned idx = static_cast<unsigned>(m);

  if (m == XsensMessage::kSampleTime) {
    if (open_ && decoded.sample_time_ticks == sample_.sample_time_ticks) {
      ++counters_.duplicate_frames;
      return std::nullopt;
    }
    CloseGroup();
    open_ = true;
    emitted_ = false;
    conflicted_ = false;
    have_mask_ = Bit(m);
    sample_ = XsensSample{};
    sample_.sample_time_ticks = decoded.sample_time_ticks;
    receive_stamp_ns_ = tf.stamp_ns;
    frames_[idx] = f;
    return std::nullopt;
  }

  if (!open_) {
    ++counters_.orphan_frames;
    return std::nullopt;
  }
  if (have_mask_ & Bit(m)) {
    const CanFrame& held = frames_[idx];
    if (held.len == f.len && std::memcmp(held.data, f.data, f.len) == 0) {
      ++counters_.duplicate_frames;
    } else {
      ++counters_.conflicting_frames;
      conflicted_ = true;
    }
    return std::nullopt;
  }
  // Keep this message's field only (decoded holds just the one message's value). Cannot fail:
  // the same frame decoded into `decoded` above.
  static_cast<void>(DecodeXsensFrame(f, m, cfg_, &sample_));
  frames_[idx] = f;
  have_mask_ |= Bit(m);

  if (emitted_ || conflicted_ || (have_mask_ & required_mask_) != required_mask_) {
    return std::nullopt;
  }
  emitted_ = true;
  // GroupCounter bookkeeping: (c - last) mod 2^16 is 1 for consecutive groups.
  const uint16_t c = sample_.group_counter;
  if (have_last_counter_) {
    const uint16_t diff = static_cast<uint16_t>(c - last_counter_);
    if (diff == 0) {
      ++counters_.duplicate_groups;
      return std::nullopt;
    }
    if (diff >= 0x8000) {
      ++counters_.counter_restarts;
    } else if (diff > 1) {
      const uint64_t missing = diff - 1u;
      if (missing > dropped_since_emit_) counters_.lost_groups += missing - dropped_since_emit_;
    }
  }
  have_last_counter_ = true;
  last_counter_ = c;
  dropped_since_emit_ = 0;
  ++counters_.samples;
  return AssembledSample{sample_, receive_stamp_ns_};
}

}  // namespace roamer::can
