// The C37.118.2 codec against what the standard fixes: the CRC's check value, the common
// header's layout, the sizes its tables give, round trips within each format's resolution,
// and refusal (counted, never a crash) of truncated frames, wrong CHK and wrong sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string_view>

#include "c37118/frame_stream.hpp"
#include "c37118/frames.hpp"

namespace wadc::c37118 {
namespace {

constexpr double kPi = std::numbers::pi;

ByteView AsBytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

PmuConfig Station(std::uint16_t idcode, bool floats) {
  PmuConfig p;
  p.station = "BUS" + std::to_string(idcode);
  p.idcode = idcode;
  p.format = {.phasors_float = floats,
              .phasors_polar = true,
              .analogs_float = floats,
              .freq_float = floats};
  p.phasors.push_back({.name = "V1", .scale_per_bit = 4.0});  // 4 V per bit
  p.analogs.push_back({.name = "SPEED_DEV", .scale_per_bit = 1e-4});
  p.analogs.push_back({.name = "EFD_DEV", .scale_per_bit = 1e-3});
  return p;
}

Config TwoStations(bool floats) {
  Config c;
  c.idcode = 7;
  c.time_base = 1'000'000;
  c.data_rate = 100;
  c.pmus = {Station(1, floats), Station(2, floats)};
  return c;
}

DataFrame Sample(const Config& c, double time_s) {
  DataFrame d;
  d.idcode = c.idcode;
  d.time = TimestampOf(time_s, c.time_base);
  for (int i = 0; i < static_cast<int>(c.pmus.size()); ++i) {
    PmuData p;
    p.stat = i == 1 ? stat::kDoNotUse : 0;
    p.phasors = {std::polar(199'000.0 + 10.0 * i, -2.5 + i)};
    p.freq_hz = 59.987 + 0.02 * i;
    p.dfreq_hz_per_s = -0.37;
    p.analogs = {0.0123, -0.456};
    d.pmus.push_back(p);
  }
  return d;
}

TEST(C37118, CrcHasTheStandardsCheckValue) {
  EXPECT_EQ(Crc16Ccitt(AsBytes("123456789")), 0x29B1);
  EXPECT_EQ(Crc16Ccitt({}), 0xFFFF);  // the initial value, nothing shifted in
}

TEST(C37118, CommonHeaderLayout) {
  CommandFrame on;
  on.idcode = 0x1234;
  on.time.soc = 0x01020304;
  on.time.fraction = 0x0A0B0C;
  on.command = Command::kDataOn;
  const Bytes f = EncodeCommand(on);
  ASSERT_EQ(f.size(), 18U);  // header 14, CMD 2, CHK 2
  EXPECT_EQ(f[0], 0xAA);
  EXPECT_EQ(f[1], 0x42);  // command frame (4), version 2 (2011)
  EXPECT_EQ(f[2] << 8 | f[3], 18);
  EXPECT_EQ(f[4] << 8 | f[5], 0x1234);
  EXPECT_EQ(f[6], 0x01);
  EXPECT_EQ(f[9], 0x04);
  EXPECT_EQ(f[10], 0x00);  // time quality
  EXPECT_EQ(f[11] << 16 | f[12] << 8 | f[13], 0x0A0B0C);
  EXPECT_EQ(f[14] << 8 | f[15], 2);
  EXPECT_EQ(f[16] << 8 | f[17], Crc16Ccitt(ByteView(f).first(16)));
}

TEST(C37118, TimestampSplitsSecondsByTimeBase) {
  const Timestamp t = TimestampOf(12.34, 1'000'000);
  EXPECT_EQ(t.soc, 12U);
  EXPECT_EQ(t.fraction, 340'000U);
  EXPECT_DOUBLE_EQ(SecondsOf(t, 1'000'000), 12.34);
  EXPECT_THROW(TimestampOf(-1.0, 1'000'000), std::invalid_argument);
}

// CFG-2's size from the standard's table: header 14, TIME_BASE 4, NUM_PMU 2, per PMU 16
// (STN) + 2 + 2 + 6 + 16 per channel name + 4 per PHUNIT and ANUNIT + 4 (FNOM, CFGCNT),
// DATA_RATE 2, CHK 2.
TEST(C37118, ConfigSizesFollowTheTables) {
  const Config c = TwoStations(true);
  const std::size_t per_pmu = 16 + 2 + 2 + 6 + 3 * 16 + 3 * 4 + 4;
  EXPECT_EQ(EncodeConfig(c, FrameType::kConfig2).size(), 14 + 4 + 2 + 2 * per_pmu + 2 + 2);
  // Data: STAT 2, a float phasor 8, FREQ and DFREQ 8, two float analogs 8; integers half.
  EXPECT_EQ(DataFrameBytes(c), 16 + 2 * (2 + 8 + 8 + 8));
  EXPECT_EQ(DataFrameBytes(TwoStations(false)), 16 + 2 * (2 + 4 + 4 + 4));
}

void ExpectSameConfig(const Config& a, const Config& b, bool cfg3) {
  EXPECT_EQ(a.idcode, b.idcode);
  EXPECT_EQ(a.time_base, b.time_base);
  EXPECT_EQ(a.data_rate, b.data_rate);
  ASSERT_EQ(a.pmus.size(), b.pmus.size());
  for (std::size_t i = 0; i < a.pmus.size(); ++i) {
    const PmuConfig &p = a.pmus[i], &q = b.pmus[i];
    EXPECT_EQ(p.station, q.station);
    EXPECT_EQ(p.idcode, q.idcode);
    EXPECT_EQ(p.format.phasors_float, q.format.phasors_float);
    EXPECT_EQ(p.format.analogs_float, q.format.analogs_float);
    ASSERT_EQ(p.phasors.size(), q.phasors.size());
    ASSERT_EQ(p.analogs.size(), q.analogs.size());
    EXPECT_EQ(p.phasors[0].name, q.phasors[0].name);
    EXPECT_NEAR(p.phasors[0].scale_per_bit, q.phasors[0].scale_per_bit, 1e-6);
    EXPECT_NEAR(p.analogs[1].scale_per_bit, q.analogs[1].scale_per_bit, 1e-9);
    if (cfg3) {
      EXPECT_EQ(p.phasors[0].component, q.phasors[0].component);
    }
  }
}

TEST(C37118, ConfigFramesRoundTrip) {
  const Config c = TwoStations(false);
  for (FrameType type : {FrameType::kConfig1, FrameType::kConfig2, FrameType::kConfig3}) {
    const Bytes f = EncodeConfig(c, type);
    EXPECT_EQ(ParseCommonHeader(f).type, type);
    ExpectSameConfig(c, ParseConfig(f), type == FrameType::kConfig3);
  }
}

// Float data round trip within float32's resolution; integers within half a unit of
// each field's resolution: 4 V a bit, 1e-4 rad, 1 mHz, 0.01 Hz/s, the analogs' scales.
TEST(C37118, DataRoundTripsWithinEachFormatsResolution) {
  for (bool floats : {true, false}) {
    const Config c = TwoStations(floats);
    const DataFrame d = Sample(c, 3.21);
    const DataFrame back = ParseData(EncodeData(c, d), c);
    EXPECT_EQ(back.time.soc, 3U);
    EXPECT_EQ(back.time.fraction, 210'000U);
    for (std::size_t i = 0; i < d.pmus.size(); ++i) {
      const PmuData &a = d.pmus[i], &b = back.pmus[i];
      EXPECT_EQ(a.stat, b.stat);
      const double mag = floats ? 2e5 * 6e-8 : 2.0, angle = floats ? 3 * 6e-8 : 0.5e-4;
      EXPECT_NEAR(std::abs(a.phasors[0]), std::abs(b.phasors[0]), mag);
      EXPECT_NEAR(std::remainder(std::arg(a.phasors[0]) - std::arg(b.phasors[0]), 2 * kPi), 0.0,
                  angle);
      EXPECT_NEAR(a.freq_hz, b.freq_hz, floats ? 60 * 6e-8 : 0.5e-3);
      EXPECT_NEAR(a.dfreq_hz_per_s, b.dfreq_hz_per_s, floats ? 1e-7 : 0.5e-2);
      EXPECT_NEAR(a.analogs[0], b.analogs[0], floats ? 1e-8 : 0.5e-4);
      EXPECT_NEAR(a.analogs[1], b.analogs[1], floats ? 1e-7 : 0.5e-3);
    }
  }
}

TEST(C37118, HeaderAndCommandRoundTrip) {
  HeaderFrame header;
  header.idcode = 7;
  header.text = "wadc-dds PMUs";
  const Bytes h = EncodeHeader(header);
  EXPECT_EQ(ParseHeader(h).text, "wadc-dds PMUs");
  for (Command cmd : {Command::kDataOff, Command::kDataOn, Command::kSendHeader,
                      Command::kSendConfig1, Command::kSendConfig2, Command::kSendConfig3}) {
    CommandFrame c;
    c.idcode = 7;
    c.command = cmd;
    EXPECT_EQ(ParseCommand(EncodeCommand(c)).command, cmd);
  }
}

FrameErrorKind KindOf(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const FrameError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "parsed";
  return FrameErrorKind::kBadField;
}

TEST(C37118, RefusesTruncatedFramesWrongCrcAndWrongSizes) {
  const Config c = TwoStations(true);
  const Bytes cfg = EncodeConfig(c, FrameType::kConfig2);
  const Bytes data = EncodeData(c, Sample(c, 1.0));
  EXPECT_EQ(KindOf([&] { ParseConfig(ByteView(cfg).first(10)); }), FrameErrorKind::kTruncated);
  EXPECT_EQ(KindOf([&] { ParseConfig(ByteView(cfg).first(cfg.size() - 1)); }),
            FrameErrorKind::kBadSize);
  Bytes flipped = data;
  flipped[20] ^= 0x01;
  EXPECT_EQ(KindOf([&] { ParseData(flipped, c); }), FrameErrorKind::kBadCrc);
  // Data that does not fit its configuration: one PMU fewer, or another stream's.
  Config one = c;
  one.pmus.pop_back();
  EXPECT_EQ(KindOf([&] { ParseData(data, one); }), FrameErrorKind::kMismatch);
  Config other = c;
  other.idcode = 8;
  EXPECT_EQ(KindOf([&] { ParseData(data, other); }), FrameErrorKind::kMismatch);
  // A consistent frame (right FRAMESIZE and CHK) whose NUM_PMU claims more than it holds.
  Config many = c;
  many.pmus.resize(1);
  Bytes short_cfg = EncodeConfig(many, FrameType::kConfig2);
  short_cfg[14 + 4 + 1] = 200;  // NUM_PMU's low byte
  const std::uint16_t crc = Crc16Ccitt(ByteView(short_cfg).first(short_cfg.size() - 2));
  short_cfg[short_cfg.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
  short_cfg[short_cfg.size() - 1] = static_cast<std::uint8_t>(crc);
  EXPECT_EQ(KindOf([&] { ParseConfig(short_cfg); }), FrameErrorKind::kTruncated);
  EXPECT_EQ(KindOf([&] { ParseCommand(data); }), FrameErrorKind::kMismatch);
}

TEST(C37118, StreamCutsFramesAndCountsWhatItSkips) {
  const Config c = TwoStations(false);
  const Bytes good = EncodeData(c, Sample(c, 1.0));
  Bytes bad_crc = good;
  bad_crc[good.size() - 1] ^= 0xFF;
  Bytes wire = {0x00, 0x13};  // noise before the first SYNC
  for (const Bytes* f : std::initializer_list<const Bytes*>{&good, &bad_crc, &good})
    wire.insert(wire.end(), f->begin(), f->end());
  wire.insert(wire.end(), good.begin(), good.begin() + 9);  // cut off by the end of the stream
  FrameStream stream;
  int frames = 0;
  for (std::size_t at = 0; at < wire.size(); at += 5) {  // arriving in pieces
    stream.Append(ByteView(wire).subspan(at, std::min<std::size_t>(5, wire.size() - at)));
    while (auto f = stream.Next()) {
      EXPECT_EQ(*f, good);
      ++frames;
    }
  }
  stream.Finish();
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(stream.refused().of(FrameErrorKind::kBadSync), 1);
  EXPECT_EQ(stream.refused().of(FrameErrorKind::kBadCrc), 1);
  EXPECT_EQ(stream.refused().of(FrameErrorKind::kTruncated), 1);
  EXPECT_EQ(stream.refused().total(), 3);
}

}  // namespace
}  // namespace wadc::c37118
