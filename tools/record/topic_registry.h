#pragma once
// The fixed topic -> type table of ROAMER-DDS, and what recording and replay need per topic:
// the omgidl schema (the type's IDL with #include flattened), CDR encoding of a received sample
// exactly as Fast DDS puts it on the wire (4-byte encapsulation header + XCDR1 body, which is what
// MCAP's "cdr" message encoding and Foxglove expect), and typed DDS readers/writers that move
// those bytes.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "roamer/core/status.h"
#include "roamer/transport/dds.h"

namespace roamer::record {

/// The IDL files of idl/, embedded at build time: file name -> text.
const std::map<std::string, std::string>& EmbeddedIdlFiles();

/// A received sample, as bytes ready for an MCAP Message record.
struct RawSample {
  const uint8_t* cdr = nullptr;  ///< encapsulation header + CDR body
  size_t size = 0;
  uint32_t seq = 0;          ///< MessageHeader.seq
  int64_t stamp_ns = 0;      ///< MessageHeader.stamp_ns (sample time)
  int64_t reception_ns = 0;  ///< host time the reader callback ran
};
using RawSampleCallback = std::function<void(const RawSample&)>;

/// Publishes CDR bytes as a typed sample. Publish() fails (with the reason) when the bytes do not
/// decode as the topic's type.
class RawPublisher {
 public:
  virtual ~RawPublisher() = default;
  virtual Status Publish(const uint8_t* cdr, size_t size) = 0;
  virtual int32_t MatchedReaders() const = 0;
  /// Bounded wait until every matched reliable reader acknowledged what was published.
  [[nodiscard]] virtual bool WaitForAcknowledgments(double timeout_s) = 0;
};

/// An open subscription; destroying it stops the callbacks.
class RawSubscription {
 public:
  virtual ~RawSubscription() = default;
  virtual uint64_t received() const = 0;
};

struct TopicInfo {
  std::string topic;      ///< e.g. "roamer/imu"
  std::string type_name;  ///< fully qualified IDL name, e.g. "roamer::msg::Imu" (MCAP schema name)
  std::string idl_file;   ///< e.g. "Imu.idl"
  std::string reader_profile, writer_profile;  ///< QoS profiles (deploy/profiles)
  /// Encodes/decodes one sample given as a type-erased pointer to the IDL type (tests, fixtures).
  std::function<Result<std::vector<uint8_t>>(const void* msg)> encode;
  /// Checks that `cdr` decodes as this type (replay checks before publishing).
  std::function<Status(const uint8_t* cdr, size_t size)> validate;
  std::function<std::unique_ptr<RawSubscription>(transport::Participant&, RawSampleCallback)>
      subscribe;
  std::function<std::unique_ptr<RawPublisher>(transport::Participant&)> advertise;
};

/// All seven topics, in a fixed order.
const std::vector<TopicInfo>& KnownTopics();
/// nullptr if `topic` is not one of ours.
const TopicInfo* FindTopic(const std::string& topic);
/// The flattened IDL text of the topic's type, for an MCAP Schema record (encoding "omgidl").
Result<std::string> SchemaText(const TopicInfo& info);

/// CDR bytes of a typed message (Fast DDS serialisation, with encapsulation header).
template <typename PubSubT>
Result<std::vector<uint8_t>> EncodeCdr(const typename PubSubT::type& msg);
/// Decodes CDR bytes; an error (never a crash or exception) if they are short or malformed.
template <typename PubSubT>
Status DecodeCdr(const uint8_t* cdr, size_t size, typename PubSubT::type* msg);

}  // namespace roamer::record
