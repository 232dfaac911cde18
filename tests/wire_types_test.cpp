// What a receiving process does with bytes that are no sample: comm::WireTypes refuses
// them where the generated PubSubTypes throw (and Fast DDS, which calls deserialize and
// getKey in its receive thread for a keyed sample without a key hash, would end the
// process). The inputs are the fuzz target idl_samples's findings, reduced.
#include <gtest/gtest.h>

#include <fastrtps/rtps/common/SerializedPayload.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "comm/wire_types.hpp"

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

SerializedPayload_t Payload(const std::vector<std::uint8_t>& bytes) {
  SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  return p;
}

// An encoded sample of `Type`, `edit`ed.
template <class Type, class Edit>
std::vector<std::uint8_t> Encoded(Edit&& edit) {
  Type type;
  typename Type::type sample;
  edit(sample);
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &p));
  return std::vector<std::uint8_t>(p.data, p.data + p.length);
}

template <class Generated>
void ExpectRefusedWhereGeneratedThrows(const std::vector<std::uint8_t>& bytes) {
  typename Generated::type sample;
  SerializedPayload_t for_generated = Payload(bytes);
  Generated generated;
  EXPECT_ANY_THROW(generated.deserialize(&for_generated, &sample));
  SerializedPayload_t for_decoding = Payload(bytes);
  wadc::comm::Decoding<Generated> decoding;
  EXPECT_FALSE(decoding.deserialize(&for_decoding, &sample));
}

TEST(WireTypes, AnEncapsulationWhoseFirstByteIsNotZeroIsRefused) {
  std::vector<std::uint8_t> bytes = Encoded<wadc::msg::PmuFramePubSubType>([](auto&) {});
  bytes[0] = 0x01;
  ExpectRefusedWhereGeneratedThrows<wadc::msg::PmuFramePubSubType>(bytes);
}

TEST(WireTypes, ABooleanThatIsNeitherZeroNorOneIsRefused) {
  std::vector<std::uint8_t> bytes =
      Encoded<wadc::msg::RolloutResultPubSubType>([](auto& r) { r.diverged(true); });
  // diverged is the one byte 0x01 of the payload after the header, the request and the
  // worker's name: make it 0x02.
  const auto at = std::find(bytes.begin() + 4 + 8 + 4, bytes.end(), std::uint8_t{0x01});
  ASSERT_NE(at, bytes.end());
  *at = 0x02;
  ExpectRefusedWhereGeneratedThrows<wadc::msg::RolloutResultPubSubType>(bytes);
}

TEST(WireTypes, AStringKeyLongerThanItsKeyBufferYieldsNoKey) {
  wadc::msg::AgentStatus status;
  status.agent(std::string(300, 'a'));
  InstanceHandle_t key;
  wadc::msg::AgentStatusPubSubType generated;
  EXPECT_ANY_THROW(generated.getKey(&status, &key, false));
  wadc::comm::Decoding<wadc::msg::AgentStatusPubSubType> decoding;
  EXPECT_FALSE(decoding.getKey(&status, &key, false));
  status.agent("area-1");
  EXPECT_TRUE(decoding.getKey(&status, &key, false));
}

long PeakRssKib() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_maxrss;
}

// The fuzz target's hang: a PMU frame whose per-SG flags claimed 4 billion entries made
// the receiver size them before reading one (16 GB for what was then an enum sequence).
// Now the claimed length is checked against the bytes that are there, and nothing big is
// allocated.
TEST(WireTypes, ASequenceLongerThanTheDatagramIsRefusedBeforeAnythingIsAllocated) {
  std::vector<std::uint8_t> bytes = Encoded<wadc::msg::PmuFramePubSubType>([](auto& f) {
    f.generators({1, 2, 3});
    f.valid({true, false, true});
  });
  const std::vector<std::uint8_t> flags = {3, 0, 0, 0, 1, 0, 1};  // little-endian length, flags
  const auto at = std::search(bytes.begin(), bytes.end(), flags.begin(), flags.end());
  ASSERT_NE(at, bytes.end());
  std::fill(at, at + 4, std::uint8_t{0xF0});  // 0xF0F0F0F0 flags claimed
  const long before_kib = PeakRssKib();
  SerializedPayload_t p = Payload(bytes);
  wadc::msg::PmuFrame frame;
  wadc::comm::Decoding<wadc::msg::PmuFramePubSubType> decoding;
  EXPECT_FALSE(decoding.deserialize(&p, &frame));
  EXPECT_LT(PeakRssKib() - before_kib, 64 * 1024) << "the claimed length was allocated";
}

TEST(WireTypes, AnEncodedSampleStillDecodes) {
  const std::vector<std::uint8_t> bytes = Encoded<wadc::msg::PmuFramePubSubType>([](auto& s) {
    s.stream(4);
    s.step(9);
  });
  SerializedPayload_t p = Payload(bytes);
  wadc::msg::PmuFrame sample;
  wadc::comm::Decoding<wadc::msg::PmuFramePubSubType> decoding;
  ASSERT_TRUE(decoding.deserialize(&p, &sample));
  EXPECT_EQ(sample.stream(), 4);
  EXPECT_EQ(sample.step(), 9);
}

}  // namespace
