// Samples of the wire types kept as the bytes that went over the wire, for `wadc record`
// and `wadc replay` (docs/record-replay.md): a reader of any wadc topic that hands out each
// sample's serialized CDR payload with who wrote it and when, a writer that sends such a
// payload again unchanged, and the watch over a domain's writers that tells the recorder
// which topics exist. A payload is admitted only when its wire type decodes it
// (wire_types.hpp), so what is recorded or replayed is always a sample the processes take.
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "comm/participant.hpp"
#include "comm/wire_types.hpp"

namespace wadc::comm {

// One sample as a reader took it: the payload with its 4-byte encapsulation header.
struct RawSample {
  std::vector<unsigned char> cdr;
  std::string writer_guid;          // the writer's GUID, "prefix|entity" in hex
  std::int64_t source_time_ns = 0;  // the writer's clock when it wrote the sample
  std::int64_t reception_time_ns = 0;
};

// Calls visit.template operator()<Type>() for each type of WireTypes, in order, with no
// instance of it made (a generated PubSubType must not be copied: its key buffer would be
// freed twice).
template <class Visit, std::size_t... I>
void ForEachWireTypeIn(Visit& visit, std::index_sequence<I...>) {
  (visit.template operator()<std::tuple_element_t<I, WireTypes>>(), ...);
}
template <class Visit>
void ForEachWireType(Visit visit) {
  ForEachWireTypeIn(visit, std::make_index_sequence<std::tuple_size_v<WireTypes>>{});
}

// The names of the wire types ("wadc::msg::PmuFrame"), WireTypes' order.
const std::vector<std::string>& WireTypeNames();

// The wire type `type_name` as a type support that keeps payloads as bytes; nullopt when it
// is no wire type.
std::optional<eprosima::fastdds::dds::TypeSupport> RawTypeOf(const std::string& type_name);

// Whether the wire type `type_name` decodes `cdr` (an unknown type decodes nothing).
bool Decodes(const std::string& type_name, const std::vector<unsigned char>& cdr);

// `payload`, made of cdr.size() bytes, holding `cdr`.
inline void FillPayload(const std::vector<unsigned char>& cdr,
                        eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  std::copy(cdr.begin(), cdr.end(), payload->data);
  payload->length = static_cast<std::uint32_t>(cdr.size());
}

// Decodes `cdr` with the wire type `Type` (one of WireTypes); false when it does not.
template <class Type>
bool DecodeWith(const std::vector<unsigned char>& cdr, typename Type::type* m) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
  FillPayload(cdr, &payload);
  Type type;
  return type.deserialize(&payload, m);
}

// Decodes `cdr` as the generated type `Message` of `PubSubType`; false when it does not.
template <class Message, class PubSubType>
bool DecodeAs(const std::vector<unsigned char>& cdr, Message* m) {
  return DecodeWith<Decoding<PubSubType>>(cdr, m);
}

// The XML profile a process's endpoint of topic `name` takes: the topic's own, its
// prefix's for a topic per sender (commands, reports), the WAMS links' for the PMU frames.
std::string ProfileOfTopic(const std::string& name);

// A reader of topic `name` of wire type `type_name` that takes payloads, with the QoS
// ProfileOfTopic names. Throws std::runtime_error when the type is no wire type.
class RawReader {
 public:
  RawReader(Participant& participant, const std::string& name, const std::string& type_name);
  std::vector<RawSample> Take();
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  eprosima::fastdds::dds::DataReader* reader_;
};

// A writer that sends recorded payloads of topic `name` unchanged.
class RawWriter {
 public:
  RawWriter(Participant& participant, const std::string& name, const std::string& type_name);
  void Write(const std::vector<unsigned char>& cdr);
  int matched() const;
  // Waits up to `timeout` for every matched reader to acknowledge what was written.
  void AwaitDelivery(std::chrono::milliseconds timeout) const;

 private:
  eprosima::fastdds::dds::DataWriter* writer_;
};

// A topic some writer on the domain offers.
struct OfferedTopic {
  std::string name;
  std::string type_name;
};

// Collects the topics of the writers a participant discovers, from Fast DDS's discovery
// thread; Take() hands the new ones to the thread that makes their readers (entities are
// not made inside a listener's callback).
class TopicWatch : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  std::vector<OfferedTopic> Take();

 private:
  std::mutex mutex_;
  std::vector<OfferedTopic> seen_;
  std::vector<OfferedTopic> fresh_;
};

}  // namespace wadc::comm
