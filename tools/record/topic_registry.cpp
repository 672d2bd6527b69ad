#include "topic_registry.h"

#include <cstring>
#include <exception>

#include "roamer/mcap/idl_resolve.h"
#include "roamer/transport/topics.h"
#include "roamer_msgs/EstimatorStatusPubSubTypes.h"
#include "roamer_msgs/HealthPubSubTypes.h"
#include "roamer_msgs/ImuPubSubTypes.h"
#include "roamer_msgs/LidarOdometryPubSubTypes.h"
#include "roamer_msgs/RadarVelocityPubSubTypes.h"
#include "roamer_msgs/StatePubSubTypes.h"

namespace roamer::record {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <typename PubSubT>
Result<std::vector<uint8_t>> EncodeCdr(const typename PubSubT::type& msg) {
  using R = Result<std::vector<uint8_t>>;
  PubSubT type;
  auto* data = const_cast<typename PubSubT::type*>(&msg);  // the Fast DDS API takes void*
  SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  std::memset(payload.data, 0, payload.max_size);  // padding is skipped, not written
  try {
    if (!type.serialize(data, &payload)) return R::Error("CDR serialisation failed");
  } catch (const std::exception& e) {
    // fastcdr throws when the buffer is short (the size provider and serialize disagree).
    return R::Error(std::string("CDR serialisation failed: ") + e.what());
  }
  return R::Ok(std::vector<uint8_t>(payload.data, payload.data + payload.length));
}

template <typename PubSubT>
Status DecodeCdr(const uint8_t* cdr, size_t size, typename PubSubT::type* msg) {
  if (size < 4) return Status::Error("CDR payload of " + std::to_string(size) + " bytes");
  // Encapsulation: 0x00 0x01 = CDR little-endian, 0x00 0x00 = big-endian (XCDR1 plain CDR).
  if (cdr[0] != 0x00 || (cdr[1] != 0x00 && cdr[1] != 0x01))
    return Status::Error("unsupported CDR encapsulation 0x" + std::to_string(cdr[0]) + "," +
                         std::to_string(cdr[1]));
  PubSubT type;
  SerializedPayload_t payload(static_cast<uint32_t>(size));
  std::memcpy(payload.data, cdr, size);
  payload.length = static_cast<uint32_t>(size);
  try {
    if (!type.deserialize(&payload, msg)) return Status::Error("CDR payload too short");
  } catch (const std::exception& e) {
    return Status::Error(std::string("malformed CDR payload: ") + e.what());
  }
  return Status::Ok();
}

namespace {

template <typename PubSubT>
class TypedSubscription : public RawSubscription {
 public:
  TypedSubscription(transport::Participant& p, const std::string& topic, const std::string& profile,
                    RawSampleCallback cb)
      : cb_(std::move(cb)) {
    reader_ = p.CreateReader<PubSubT>(
        topic, profile, [this](const typename PubSubT::type& m, const transport::SampleMeta& meta) {
          OnSample(m, meta);
        });
  }
  ~TypedSubscription() override { reader_->Close(); }
  uint64_t received() const override { return reader_->received(); }

 private:
  // Runs on the reader's listener thread; one thread per reader, so type_ and buffer_ need no lock.
  void OnSample(const typename PubSubT::type& m, const transport::SampleMeta& meta) {
    auto* data = const_cast<typename PubSubT::type*>(&m);
    const uint32_t need = type_.getSerializedSizeProvider(data)();
    if (payload_.max_size < need) payload_.reserve(need);
    // fastcdr skips alignment padding without writing it: zero the buffer so the stored bytes
    // depend on the sample only, not on the previous one.
    std::memset(payload_.data, 0, payload_.max_size);
    payload_.length = 0;
    try {
      if (!type_.serialize(data, &payload_)) return;
    } catch (const std::exception&) {
      return;
    }
    RawSample s;
    s.cdr = payload_.data;
    s.size = payload_.length;
    s.seq = m.header().seq();
    s.stamp_ns = m.header().stamp_ns();
    s.reception_ns = meta.reception_ns;
    cb_(s);
  }

  RawSampleCallback cb_;
  PubSubT type_;
  SerializedPayload_t payload_{1024};
  std::unique_ptr<transport::Reader<PubSubT>> reader_;
};

template <typename PubSubT>
class TypedPublisher : public RawPublisher {
 public:
  TypedPublisher(transport::Participant& p, const std::string& topic, const std::string& profile)
      : writer_(p.CreateWriter<PubSubT>(topic, profile)) {}
  Status Publish(const uint8_t* cdr, size_t size) override {
    typename PubSubT::type msg;
    if (Status s = DecodeCdr<PubSubT>(cdr, size, &msg); !s) return s;
    if (!writer_->Write(msg)) return Status::Error("DDS write refused");
    return Status::Ok();
  }
  int32_t MatchedReaders() const override { return writer_->MatchedReaders(); }
  bool WaitForAcknowledgments(double timeout_s) override { return writer_->WaitForAcknowledgments(timeout_s); }

 private:
  std::unique_ptr<transport::Writer<PubSubT>> writer_;
};

template <typename PubSubT>
TopicInfo Make(const char* topic, const char* type_name, const char* idl_file,
               const char* reader_profile, const char* writer_profile) {
  TopicInfo t;
  t.topic = topic;
  t.type_name = type_name;
  t.idl_file = idl_file;
  t.reader_profile = reader_profile;
  t.writer_profile = writer_profile;
  t.encode = [](const void* msg) {
    return EncodeCdr<PubSubT>(*static_cast<const typename PubSubT::type*>(msg));
  };
  t.validate = [](const uint8_t* cdr, size_t size) {
    typename PubSubT::type msg;
    return DecodeCdr<PubSubT>(cdr, size, &msg);
  };
  const std::string topic_s = topic, reader_s = reader_profile, writer_s = writer_profile;
  t.subscribe = [topic_s, reader_s](transport::Participant& p, RawSampleCallback cb) {
    return std::unique_ptr<RawSubscription>(
        new TypedSubscription<PubSubT>(p, topic_s, reader_s, std::move(cb)));
  };
  t.advertise = [topic_s, writer_s](transport::Participant& p) {
    return std::unique_ptr<RawPublisher>(new TypedPublisher<PubSubT>(p, topic_s, writer_s));
  };
  return t;
}

}  // namespace

const std::vector<TopicInfo>& KnownTopics() {
  using namespace roamer::transport;
  using namespace roamer::msg;
  static const std::vector<TopicInfo> topics = {
      Make<ImuPubSubType>(kTopicImu, "roamer::msg::Imu", "Imu.idl", kImuReader, kImuWriter),
      Make<RadarVelocityPubSubType>(kTopicRadarVelocity, "roamer::msg::RadarVelocity",
                                    "RadarVelocity.idl", kRadarReader, kRadarWriter),
      Make<LidarOdometryPubSubType>(kTopicLidarOdometry, "roamer::msg::LidarOdometry",
                                    "LidarOdometry.idl", kLidarReader, kLidarWriter),
      Make<StatePubSubType>(kTopicState, "roamer::msg::State", "State.idl", kStateReader,
                            kStateWriter),
      Make<StatePubSubType>(kTopicStateSmoothed, "roamer::msg::State", "State.idl", kStateReader,
                            kStateWriter),
      Make<SensorStatusPubSubType>(kTopicSensorStatus, "roamer::msg::SensorStatus", "Health.idl",
                                   kStatusReader, kStatusWriter),
      Make<ServiceHealthPubSubType>(kTopicHealth, "roamer::msg::ServiceHealth", "Health.idl",
                                    kHealthReader, kHealthWriter),
      Make<EstimatorStatusPubSubType>(kTopicEstimatorStatus, "roamer::msg::EstimatorStatus",
                                      "EstimatorStatus.idl", kEstimatorStatusReader,
                                      kEstimatorStatusWriter),
  };
  return topics;
}

const TopicInfo* FindTopic(const std::string& topic) {
  for (const auto& t : KnownTopics())
    if (t.topic == topic) return &t;
  return nullptr;
}

Result<std::string> SchemaText(const TopicInfo& info) {
  const auto& files = EmbeddedIdlFiles();
  return mcap::ResolveIdlIncludes(info.idl_file, [&files](const std::string& name) {
    auto it = files.find(name);
    return it == files.end() ? std::nullopt : std::optional<std::string>(it->second);
  });
}

// The codec is used with these types only.
#define ROAMER_CDR_CODEC(T)                                        \
  template Result<std::vector<uint8_t>> EncodeCdr<roamer::msg::T>( \
      const roamer::msg::T::type& msg);                            \
  template Status DecodeCdr<roamer::msg::T>(const uint8_t*, size_t, roamer::msg::T::type*);
ROAMER_CDR_CODEC(ImuPubSubType)
ROAMER_CDR_CODEC(RadarVelocityPubSubType)
ROAMER_CDR_CODEC(LidarOdometryPubSubType)
ROAMER_CDR_CODEC(StatePubSubType)
ROAMER_CDR_CODEC(SensorStatusPubSubType)
ROAMER_CDR_CODEC(ServiceHealthPubSubType)
ROAMER_CDR_CODEC(EstimatorStatusPubSubType)
#undef ROAMER_CDR_CODEC

}  // namespace roamer::record
