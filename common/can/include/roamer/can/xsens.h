#pragma once
// Xsens MTi (600-series) CAN output: message layout, configuration, and single-frame encode/decode.
// Grouping frames into samples is XsensAssembler (xsens_assembler.h); mapping SampleTime to the
// host clock is SensorClockMapper (sensor_clock.h).
//
// Every data message is a fixed-size payload of big-endian two's-complement fields:
//   SampleTime       u32   SampleTimeFine ticks (10 kHz by default)            DLC 4
//   GroupCounter     u16   increments once per output sample group             DLC 2
//   StatusWord       u32   Xsens status bits                                   DLC 4
//   RateOfTurn     3×i16   gyro_lsb_radps per LSB (2⁻⁹ rad/s)                  DLC 6
//   Acceleration   3×i16   accel_lsb_mps2 per LSB (2⁻⁸ m/s²)                   DLC 6
//   optional: DeltaV 3×i16 (DLC 6), DeltaQ 4×i16 w,x,y,z (DLC 8),
//             FreeAcceleration 3×i16 (DLC 6), Temperature i16 (DLC 2).
// The identifiers, their length (11/29 bit) and the scales can be changed on the sensor, so all
// of them are configuration.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "roamer/can/can_frame.h"
#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::can {

/// CAN output configuration of the sensor (must match what the MTi is configured to send).
struct XsensCanConfig {
  uint32_t sample_time_id = 0x005;               ///< SampleTimeFine message id
  uint32_t group_counter_id = 0x006;             ///< GroupCounter message id
  uint32_t status_word_id = 0x011;               ///< StatusWord message id
  uint32_t rate_of_turn_id = 0x032;              ///< RateOfTurn message id
  uint32_t acceleration_id = 0x034;              ///< Acceleration message id
  std::optional<uint32_t> delta_v_id;            ///< DeltaV message id, if enabled on the sensor
  std::optional<uint32_t> delta_q_id;            ///< DeltaQ message id, if enabled
  std::optional<uint32_t> free_acceleration_id;  ///< FreeAcceleration message id, if enabled
  std::optional<uint32_t> temperature_id;        ///< Temperature message id, if enabled
  bool extended_id = false;                      ///< ids are 29-bit (CAN 2.0B) instead of 11-bit
  double accel_lsb_mps2 = 1.0 / 256.0;           ///< Acceleration scale [m/s² per LSB] (2⁻⁸)
  double gyro_lsb_radps = 1.0 / 512.0;           ///< RateOfTurn scale [rad/s per LSB] (2⁻⁹)
  double delta_v_lsb_mps = 1.0 / 1024.0;         ///< DeltaV scale [m/s per LSB]
  double delta_q_lsb =
      1.0 / 32768.0;  ///< DeltaQ component scale [1 per LSB] (2⁻¹⁵; w≈1 saturates at 1−2⁻¹⁵)
  double free_accel_lsb_mps2 = 1.0 / 256.0;   ///< FreeAcceleration scale [m/s² per LSB]
  double temperature_lsb_degc = 1.0 / 256.0;  ///< Temperature scale [°C per LSB]
  double sample_time_tick_s = 1e-4;           ///< SampleTimeFine tick [s] (10 kHz counter)
  double output_rate_hz = 400.0;              ///< configured output (group) rate [Hz]

  /// Why the configuration is unusable (ids out of range or duplicated, scales not positive…).
  Status Validate() const;
};

/// One decoded sensor sample, in sensor units converted to SI (sensor time, not host time).
struct XsensSample {
  uint32_t sample_time_ticks = 0;               ///< SampleTimeFine [ticks of sample_time_tick_s]
  uint16_t group_counter = 0;                   ///< GroupCounter (wraps at 2¹⁶)
  uint32_t status = 0;                          ///< StatusWord bits
  Vec3 accel_mps2 = Vec3::Zero();               ///< specific force, sensor frame [m/s²]
  Vec3 gyro_radps = Vec3::Zero();               ///< angular rate, sensor frame [rad/s]
  std::optional<Vec3> delta_v_mps;              ///< DeltaV over the sample interval [m/s]
  std::optional<Eigen::Vector4d> delta_q_wxyz;  ///< DeltaQ (w, x, y, z) over the interval
  std::optional<Vec3> free_accel_mps2;          ///< acceleration without gravity [m/s²]
  std::optional<double> temperature_degc;       ///< sensor temperature [°C]
};

/// Encodes one sample as the sensor sends it, in order SampleTime, GroupCounter, StatusWord,
/// RateOfTurn, Acceleration, then the enabled optional messages for which the sample has a value.
/// Values are quantised by rounding to the nearest LSB and saturated to int16; NaN encodes as 0.
std::vector<CanFrame> EncodeXsensSample(const XsensSample& s, const XsensCanConfig& cfg);

/// The message kinds of the Xsens CAN output.
enum class XsensMessage : uint8_t {
  kUnknown = 0,
  kSampleTime,
  kGroupCounter,
  kStatusWord,
  kRateOfTurn,
  kAcceleration,
  kDeltaV,
  kDeltaQ,
  kFreeAcceleration,
  kTemperature,
};
const char* ToString(XsensMessage m);

/// Which message a frame carries by id and id length (kUnknown if none). Error, remote and FD
/// frames are never Xsens data (kUnknown).
XsensMessage ClassifyXsensFrame(const CanFrame& f, const XsensCanConfig& cfg);
/// Payload length the message must have [bytes] (0 for kUnknown).
uint8_t XsensMessageLength(XsensMessage m);

/// Decodes the payload of one frame of kind `m` into the matching field(s) of *s.
/// Returns an error (and leaves *s unchanged) if the length is wrong for the message.
Status DecodeXsensFrame(const CanFrame& f, XsensMessage m, const XsensCanConfig& cfg,
                        XsensSample* s);

}  // namespace roamer::can
