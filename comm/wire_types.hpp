// The wire types of idl/wadc.idl as the endpoints register them. Whatever arrives from the
// network is decoded by these, in Fast DDS's receive thread (a keyed sample without a key
// hash) or in a take(): the generated PubSubTypes let fastcdr's exceptions other than
// NotEnoughMemory out of deserialize (a non-zero first byte of the encapsulation, a boolean
// that is neither 0 nor 1) and every exception out of getKey (a string key longer than its
// key buffer). One datagram would then end the receiving process. Here every such sample
// is refused instead: Fast DDS drops a sample it cannot decode or key.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <tuple>

#include "idl/wadcPubSubTypes.h"

namespace wadc::comm {

template <class Generated>
class Decoding final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override {
    try {
      return Generated::getKey(data, handle, force_md5);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

// Every wire type, one a line: the endpoints (endpoints.hpp) and the decoding fuzz target
// (fuzz/idl_samples_target.cpp) take them from here, and that target checks that every
// struct of idl/wadc.idl is in this list. A new type goes at the end: an input picks its
// type by its first byte modulo the count, so a regression input (fuzz/regressions/) whose
// first byte is the count or more must then be given its type's index instead.
using WireTypes =
    std::tuple<Decoding<msg::PlantMeasurementPubSubType>, Decoding<msg::PmuFramePubSubType>,
               Decoding<msg::CommandFramePubSubType>, Decoding<msg::PolicyPubSubType>,
               Decoding<msg::SimClockPubSubType>, Decoding<msg::AgentStatusPubSubType>,
               Decoding<msg::TrainingSetupPubSubType>, Decoding<msg::RolloutRequestPubSubType>,
               Decoding<msg::RolloutResultPubSubType>, Decoding<msg::ScenarioRunRequestPubSubType>,
               Decoding<msg::ScenarioRunResultPubSubType>, Decoding<msg::AgentReportPubSubType>,
               Decoding<msg::SweepCasePubSubType>>;

}  // namespace wadc::comm
