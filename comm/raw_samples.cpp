#include "comm/raw_samples.hpp"

#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <cstring>
#include <functional>
#include <sstream>
#include <tuple>
#include <utility>

#include "comm/wams_profiles.hpp"
#include "comm/wire_types.hpp"

namespace wadc::comm {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

// What the raw type support's samples hold.
struct Payload {
  std::vector<unsigned char> cdr;
};

// A wire type's payloads as bytes: the type name, size bound and keying of the wire type
// `decoder` (a Decoding<> of wire_types.hpp), which also checks that each payload decodes
// and computes a keyed sample's key from its decoded fields.
class RawType final : public dds::TopicDataType {
 public:
  explicit RawType(std::unique_ptr<dds::TopicDataType> decoder) : decoder_(std::move(decoder)) {
    setName(decoder_->getName());
    m_typeSize = decoder_->m_typeSize;
    m_isGetKeyDefined = decoder_->m_isGetKeyDefined;
  }

  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto& cdr = static_cast<Payload*>(data)->cdr;
    if (cdr.size() < 4 || cdr.size() > payload->max_size) return false;
    std::memcpy(payload->data, cdr.data(), cdr.size());
    payload->length = static_cast<std::uint32_t>(cdr.size());
    // The encapsulation's second byte: 1 little endian (CDR_LE), 0 big endian.
    payload->encapsulation = cdr[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }

  bool deserialize(SerializedPayload_t* payload, void* data) override {
    if (!DecodesPayload(payload)) return false;
    static_cast<Payload*>(data)->cdr.assign(payload->data, payload->data + payload->length);
    return true;
  }

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size = static_cast<std::uint32_t>(static_cast<Payload*>(data)->cdr.size());
    return [size] { return size; };
  }

  void* createData() override { return new Payload(); }
  void deleteData(void* data) override { delete static_cast<Payload*>(data); }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    auto& cdr = static_cast<Payload*>(data)->cdr;
    SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
    FillPayload(cdr, &payload);
    void* decoded = decoder_->createData();
    const bool keyed =
        decoder_->deserialize(&payload, decoded) && decoder_->getKey(decoded, handle, force_md5);
    decoder_->deleteData(decoded);
    return keyed;
  }

  bool DecodesPayload(SerializedPayload_t* payload) {
    void* decoded = decoder_->createData();
    const std::uint32_t position = payload->pos;
    const bool ok = decoder_->deserialize(payload, decoded);
    payload->pos = position;
    decoder_->deleteData(decoded);
    return ok;
  }

 private:
  std::unique_ptr<dds::TopicDataType> decoder_;
};

// A new instance of the wire type named `type_name`, or null.
std::unique_ptr<dds::TopicDataType> WireType(const std::string& type_name) {
  std::unique_ptr<dds::TopicDataType> found;
  ForEachWireType([&]<class Type>() {
    if (found == nullptr && Type().getName() == type_name) found = std::make_unique<Type>();
  });
  return found;
}

std::int64_t Nanoseconds(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 + t.nanosec();
}

dds::TypeSupport RequireRawType(const std::string& type_name, const std::string& topic) {
  std::optional<dds::TypeSupport> type = RawTypeOf(type_name);
  if (!type) throw std::runtime_error(topic + ": '" + type_name + "' is no wadc wire type");
  return *type;
}

}  // namespace

const std::vector<std::string>& WireTypeNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    ForEachWireType([&]<class Type>() { out.push_back(Type().getName()); });
    return out;
  }();
  return names;
}

std::optional<dds::TypeSupport> RawTypeOf(const std::string& type_name) {
  std::unique_ptr<dds::TopicDataType> decoder = WireType(type_name);
  if (decoder == nullptr) return std::nullopt;
  return dds::TypeSupport(new RawType(std::move(decoder)));
}

bool Decodes(const std::string& type_name, const std::vector<unsigned char>& cdr) {
  std::unique_ptr<dds::TopicDataType> decoder = WireType(type_name);
  if (decoder == nullptr) return false;
  RawType raw(std::move(decoder));
  SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
  FillPayload(cdr, &payload);
  return raw.DecodesPayload(&payload);
}

std::string ProfileOfTopic(const std::string& name) {
  if (topic::IsPmu(name)) return kWamsProfile;
  for (const char* per_sender : {topic::kCommand, topic::kReport}) {
    if (name.rfind(std::string(per_sender) + "/", 0) == 0) return per_sender;
  }
  return name;
}

RawReader::RawReader(Participant& participant, const std::string& name,
                     const std::string& type_name)
    : reader_(participant.CreateReader(participant.TopicOf(name, RequireRawType(type_name, name)),
                                       ProfileOfTopic(name))) {}

std::vector<RawSample> RawReader::Take() {
  std::vector<RawSample> out;
  Payload payload;
  dds::SampleInfo info;
  while (reader_->take_next_sample(&payload, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    RawSample& s = out.emplace_back();
    s.cdr = std::move(payload.cdr);
    std::ostringstream guid;
    guid << info.sample_identity.writer_guid();
    s.writer_guid = guid.str();
    s.source_time_ns = Nanoseconds(info.source_timestamp);
    s.reception_time_ns = Nanoseconds(info.reception_timestamp);
  }
  return out;
}

RawWriter::RawWriter(Participant& participant, const std::string& name,
                     const std::string& type_name)
    : writer_(participant.CreateWriter(participant.TopicOf(name, RequireRawType(type_name, name)),
                                       ProfileOfTopic(name))) {}

void RawWriter::Write(const std::vector<unsigned char>& cdr) {
  Payload payload{cdr};
  if (!writer_->write(&payload)) ThrowWriteFailed(writer_->get_topic()->get_name());
}

int RawWriter::matched() const {
  dds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

void RawWriter::AwaitDelivery(std::chrono::milliseconds timeout) const {
  AwaitDeliveryOf(*writer_, timeout);
}

void TopicWatch::on_publisher_discovery(dds::DomainParticipant*,
                                        eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
  OfferedTopic t{info.info.topicName().to_string(), info.info.typeName().to_string()};
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const OfferedTopic& s : seen_) {
    if (s.name == t.name && s.type_name == t.type_name) return;
  }
  seen_.push_back(t);
  fresh_.push_back(std::move(t));
}

std::vector<OfferedTopic> TopicWatch::Take() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(fresh_, {});
}

}  // namespace wadc::comm
