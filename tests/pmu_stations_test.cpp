// What the gateway puts in its stations' blocks (pmu_gateway/pmu_stations.hpp), no DDS: a
// station per SG with its IDCODE, the phasor the operating point and the rotor angle give,
// DFREQ as the backward difference, the STAT bits of an invalid and of an absent sample,
// steps in order and each once; the scenario's c37118 section and its refusals; and one
// stream's TCP server answering the standard's commands on the loopback.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>

#include "c37118/frames.hpp"
#include "core/error.hpp"
#include "pmu_gateway/c37118_server.hpp"
#include "pmu_gateway/pmu_stations.hpp"
#include "test_paths.hpp"

namespace wadc::gateway {
namespace {

const Scenario& C37118Scenario() {
  static const Scenario s = LoadScenario(test::SourcePath("scenarios/launch/c37118.yaml"));
  return s;
}

GeneratorSample SampleOf(int g, long long step, double delta, double f_hz) {
  GeneratorSample x;
  x.generator = g;
  x.step = step;
  x.time_s = 0.01 * static_cast<double>(step);
  x.state = {delta, 0.5, 0.0, -0.25};
  x.bus_frequency_hz = f_hz;
  return x;
}

TEST(PmuStations, ScenarioSectionReadsItsStreams) {
  const Scenario& s = C37118Scenario();
  ASSERT_TRUE(s.has_c37118);
  ASSERT_EQ(s.c37118.streams.size(), 2U);
  EXPECT_EQ(s.c37118.streams[0].port, 47120);
  EXPECT_FALSE(s.c37118.streams[0].integer);
  EXPECT_TRUE(s.c37118.streams[1].integer);
  const std::string bad =
      test::WriteTemp("c37118_bad.yaml", "case: " + test::Ieee68() +
                                             "\nhorizon_s: 1\nc37118: {streams: [{port: 0}]}\n");
  try {
    LoadScenario(bad);
    FAIL() << "port 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c37118.streams[0].port"), std::string::npos) << e.what();
  }
}

TEST(PmuStations, OneStationPerGeneratorInTheStreamsFormat) {
  const Scenario& s = C37118Scenario();
  PmuStations stations(s);
  const c37118::Config c = stations.ConfigOf(s.c37118.streams[1], {});
  ASSERT_EQ(c.pmus.size(), s.grid.generators.size());
  EXPECT_EQ(c.idcode, 2);
  EXPECT_EQ(c.data_rate, 100);  // 1 / step_s
  EXPECT_EQ(c.pmus[3].idcode, 1003);
  EXPECT_FALSE(c.pmus[3].format.phasors_float);
  EXPECT_EQ(c.pmus[3].phasors[0].component, c37118::PhasorComponent::kPositiveSequence);
  // 1.5 pu of the phase-to-neutral base fits the unsigned 16-bit magnitude.
  EXPECT_GE(65535 * c.pmus[3].phasors[0].scale_per_bit, 1.5 * 345e3 / std::sqrt(3.0));
  // Every configuration frame type carries it.
  for (c37118::FrameType t :
       {c37118::FrameType::kConfig1, c37118::FrameType::kConfig2, c37118::FrameType::kConfig3}) {
    EXPECT_EQ(c37118::ParseConfig(c37118::EncodeConfig(c, t)).pmus.size(), c.pmus.size());
  }
}

TEST(PmuStations, BlocksFollowTheOperatingPointAndTheSamples) {
  const Scenario& s = C37118Scenario();
  PmuStations stations(s);
  const int ng = stations.generators();
  StepAssembler assembler(ng, 10);
  for (long long step : {0, 1}) {
    for (int g = 0; g < ng; ++g) {
      GeneratorSample x = SampleOf(g, step, 0.1 * static_cast<double>(step), 60.0 + 0.02 * step);
      x.valid = !(g == 2 && step == 1);
      if (g == 5 && step == 1) continue;  // G6's sample of step 1 does not come
      assembler.Add(x);
    }
  }
  std::vector<StepSamples> ready = assembler.Ready();
  ASSERT_EQ(ready.size(), 1U);    // step 1 waits for G6 ...
  ready = assembler.Ready(true);  // ... until flushed
  ASSERT_EQ(ready.size(), 1U);
  EXPECT_EQ(ready[0].step, 1);
  const std::vector<c37118::PmuData> blocks = stations.Measure(ready[0]);
  const int bus = s.grid.BusIndex(s.grid.generators[0].bus);
  const double base_v = 345e3 / std::sqrt(3.0);
  EXPECT_NEAR(std::abs(blocks[0].phasors[0]), base_v * s.power_flow.vm(bus), 1e-6);
  EXPECT_NEAR(std::arg(blocks[0].phasors[0]), s.power_flow.va_rad(bus) + 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(blocks[0].freq_hz, 60.02);
  EXPECT_DOUBLE_EQ(blocks[0].analogs[0], 0.5);    // speed deviation
  EXPECT_DOUBLE_EQ(blocks[0].analogs[1], -0.25);  // field voltage deviation
  EXPECT_EQ(blocks[0].stat, 0);
  EXPECT_EQ(blocks[2].stat & c37118::stat::kDataErrorMask, c37118::stat::kDoNotUse);
  EXPECT_EQ(blocks[5].stat & c37118::stat::kDataErrorMask, c37118::stat::kAbsentData);
  EXPECT_TRUE(std::isnan(blocks[5].freq_hz));
  // A sample of a step already sent is late, not sent again.
  assembler.Add(SampleOf(5, 1, 0.0, 60.0));
  EXPECT_EQ(assembler.late(), 1);
  EXPECT_TRUE(assembler.Ready(true).empty());
}

TEST(PmuStations, DfreqIsTheBackwardDifference) {
  const Scenario& s = C37118Scenario();
  PmuStations stations(s);
  StepAssembler assembler(stations.generators(), 10);
  for (long long step : {4, 6}) {  // step 5 lost for every SG
    for (int g = 0; g < stations.generators(); ++g) {
      assembler.Add(SampleOf(g, step, 0.0, step == 4 ? 60.0 : 60.01));
    }
  }
  const std::vector<StepSamples> ready = assembler.Ready();
  ASSERT_EQ(ready.size(), 2U);
  EXPECT_EQ(stations.Measure(ready[0])[0].dfreq_hz_per_s, 0.0);  // no earlier sample
  EXPECT_NEAR(stations.Measure(ready[1])[0].dfreq_hz_per_s, 0.01 / 0.02, 1e-9);
}

// A peer of a C37118Server on the loopback: sends command frames, reads whole frames.
class Peer {
 public:
  explicit Peer(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_port = htons(static_cast<std::uint16_t>(port));
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd_, reinterpret_cast<sockaddr*>(&at), sizeof at), 0);
  }
  ~Peer() { ::close(fd_); }
  void Send(std::uint16_t idcode, c37118::Command command) {
    c37118::CommandFrame c;
    c.idcode = idcode;
    c.command = command;
    const c37118::Bytes f = c37118::EncodeCommand(c);
    ASSERT_EQ(::send(fd_, f.data(), f.size(), 0), static_cast<ssize_t>(f.size()));
  }
  // The frames that arrived while `server` polled `polls` times.
  std::vector<c37118::Bytes> Frames(C37118Server& server, int polls) {
    std::vector<c37118::Bytes> frames;
    for (int i = 0; i < polls; ++i) {
      server.Poll(std::chrono::milliseconds(5));
      std::uint8_t buffer[65536];
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT);
      if (n > 0) stream_.Append(c37118::ByteView(buffer, static_cast<std::size_t>(n)));
      while (auto f = stream_.Next()) frames.push_back(*f);
    }
    return frames;
  }

 private:
  int fd_;
  c37118::FrameStream stream_;
};

c37118::FrameType TypeOf(const c37118::Bytes& frame) {
  return c37118::ParseCommonHeader(frame).type;
}

// The standard's commands on one connection: each configuration and the header on request,
// data only between data on and data off, commands for another stream ignored.
TEST(C37118Server, AnswersTheStandardsCommands) {
  const Scenario& s = C37118Scenario();
  PmuStations stations(s);
  const C37118Stream stream = s.c37118.streams[0];
  C37118Server::Replies replies;
  replies.config = [&](c37118::FrameType t) {
    return c37118::EncodeConfig(stations.ConfigOf(stream, {}), t);
  };
  replies.header = [] {
    c37118::HeaderFrame h;
    h.idcode = 1;
    h.text = "test";
    return c37118::EncodeHeader(h);
  };
  C37118Server server("127.0.0.1", 0, 1, replies);
  ASSERT_GT(server.port(), 0);
  Peer peer(server.port());
  const c37118::Bytes data = c37118::EncodeData(stations.ConfigOf(stream, {}), [&] {
    c37118::DataFrame d;
    d.idcode = 1;
    StepSamples empty;
    empty.by_generator.assign(static_cast<std::size_t>(stations.generators()), nullptr);
    d.pmus = stations.Measure(empty);
    return d;
  }());
  peer.Frames(server, 2);  // accepted
  server.SendData(data);   // data is off: not sent
  peer.Send(1, c37118::Command::kSendConfig3);
  peer.Send(1, c37118::Command::kSendConfig1);
  peer.Send(1, c37118::Command::kSendHeader);
  peer.Send(7, c37118::Command::kSendConfig2);  // another stream's
  std::vector<c37118::Bytes> got = peer.Frames(server, 4);
  ASSERT_EQ(got.size(), 3U);
  EXPECT_EQ(TypeOf(got[0]), c37118::FrameType::kConfig3);
  EXPECT_EQ(TypeOf(got[1]), c37118::FrameType::kConfig1);
  EXPECT_EQ(TypeOf(got[2]), c37118::FrameType::kHeader);
  peer.Send(1, c37118::Command::kDataOn);
  peer.Frames(server, 2);
  server.SendData(data);
  got = peer.Frames(server, 2);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], data);
  peer.Send(1, c37118::Command::kDataOff);
  peer.Frames(server, 2);
  server.SendData(data);
  EXPECT_TRUE(peer.Frames(server, 2).empty());
  EXPECT_EQ(server.counts().commands, 6);
  EXPECT_EQ(server.counts().commands_ignored, 1);
  EXPECT_EQ(server.counts().data_frames_sent, 1);
}

}  // namespace
}  // namespace wadc::gateway
