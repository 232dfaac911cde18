// The link emulation's classification of received datagrams (comm/link_emulation.cpp) on
// RTPS messages as Fast DDS 2.9 sends a PMU writer's (the datagram fuzz target's seeds):
// a matched writer's DATA, HEARTBEAT and GAP keep to its link's delay, anything else
// passes at once, and no prefix of a message (a datagram cut short) is read past its end.
#include <gtest/gtest.h>

#include <optional>

#include "comm/link_emulation.hpp"
#include "comm/wire_types.hpp"
#include "fuzz/rtps_wire.hpp"

namespace {

namespace w = wadc::fuzz::rtps;
using eprosima::fastrtps::rtps::SerializedPayload_t;

constexpr double kStepS = 0.01;

wadc::ChannelModel Links() {
  wadc::ChannelModel channel;
  for (int g = 0; g < 16; ++g) {
    channel.delay_steps.push_back(g + 1);  // SG g's link: (g + 1) steps
    channel.loss_probability.push_back(0.0);
  }
  return channel;
}

w::Bytes PmuPayload(short generator) {
  wadc::comm::Decoding<wadc::msg::PmuFramePubSubType> type;
  wadc::msg::PmuFrame sample;
  sample.stream(generator);
  SerializedPayload_t p(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &p));
  return w::Bytes(p.data, p.data + p.length);
}

std::optional<double> Hold(wadc::comm::LinkEmulation& e, const w::Bytes& datagram) {
  return e.HoldFor(datagram.data(), static_cast<std::uint32_t>(datagram.size()));
}

TEST(LinkEmulation, AMatchedPmuWriterKeepsToItsLinksDelay) {
  wadc::comm::LinkEmulation e(Links(), kStepS);
  w::MatchWriter(&e, w::kFirstWriter);
  const w::Bytes data = w::Message(
      w::kFirstWriter, {w::InfoTimestamp(), w::Data(w::kFirstWriter, PmuPayload(4), true)});
  EXPECT_EQ(Hold(e, data), e.delay_s(4));
  EXPECT_EQ(Hold(e, w::Message(w::kFirstWriter, {w::Heartbeat(w::kFirstWriter)})), e.delay_s(4));
  EXPECT_EQ(Hold(e, w::Message(w::kFirstWriter, {w::Gap(w::kFirstWriter)})), e.delay_s(4));
  EXPECT_EQ(e.counts()[4].delayed, 3);
}

TEST(LinkEmulation, OtherWritersAndBrokenMessagesPassAtOnce) {
  wadc::comm::LinkEmulation e(Links(), kStepS);
  w::MatchWriter(&e, w::kFirstWriter);
  EXPECT_EQ(
      Hold(e, w::Message(w::kForeignWriter, {w::Data(w::kForeignWriter, PmuPayload(4), false)})),
      0.0);
  EXPECT_EQ(Hold(e, w::Message(w::kFirstWriter, {w::Data(w::kFirstWriter, PmuPayload(16), false)})),
            0.0)
      << "a generator the case does not have";
  const w::Bytes data =
      w::Message(w::kFirstWriter, {w::Data(w::kFirstWriter, PmuPayload(7), true)});
  for (std::size_t size = 0; size < data.size(); ++size) {
    const w::Bytes cut(data.begin(), data.begin() + static_cast<long>(size));
    const std::optional<double> hold = Hold(e, cut);
    ASSERT_TRUE(hold == 0.0 || hold == e.delay_s(7)) << "cut to " << size << " bytes";
  }
}

}  // namespace
