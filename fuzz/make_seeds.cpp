// Writes the binary seed corpora of the wire fuzz targets into OUT, from the wire types
// themselves (so a type added to comm::WireTypes gets its seed with no file to edit):
//   OUT/idl_samples/<index>-<type>.bin   the type's index, then one encoded sample
//   OUT/rtps_datagram/<what>.bin         RTPS messages as Fast DDS 2.9 sends a PMU
//                                         writer's DATA, HEARTBEAT and GAP (rtps_wire.hpp)
//   OUT/c37118_frames/<what>.bin         C37.118.2 streams as pmu_gateway's peers see them:
//                                         a configuration frame, then data; commands
// Usage: fuzz_make_seeds OUT
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "c37118/frames.hpp"
#include "comm/wire_types.hpp"
#include "fuzz/rtps_wire.hpp"

namespace {

namespace fs = std::filesystem;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using Bytes = std::vector<std::uint8_t>;

void Write(const fs::path& file, const Bytes& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

// Samples with their sequences and strings filled, where the type has any, so that the
// mutations start from lengths and contents a receiver really sees.
template <class Sample>
void Fill(Sample&) {}
void Fill(wadc::msg::PlantMeasurement& m) {
  m.step(12);
  m.wadc_state(std::vector<double>(64, 0.25));
  m.bus_frequency_hz(std::vector<double>(16, 60.0));
}
void Fill(wadc::msg::PmuFrame& m) {  // one SG's frame, as a link-emulated PMU sends it
  m.stream(4);
  m.area(1);
  m.step(12);
  m.generators({4});
  m.state({0.01, -0.002, 0.0, 0.03});
  m.bus_frequency_hz({60.0});
  m.valid({true});
}
void Fill(wadc::msg::CommandFrame& m) {
  m.control_node({0, 16});
  m.step({12, 12});
  m.value({0.01, -0.02});
  m.oldest_sample_age_s({0.02, 0.1});
}
void Fill(wadc::msg::Policy& m) { m.gain_row(std::vector<double>(64, -0.5)); }
void Fill(wadc::msg::SimClock& m) { m.reason("horizon reached"); }
void Fill(wadc::msg::AgentStatus& m) {
  m.agent("area-1");
  m.message("ready");
}
void Fill(wadc::msg::AgentReport& m) {
  m.agent("area-1");
  m.json(R"({"agent": "area-1", "actuators": []})");
}
void Fill(wadc::msg::TrainingSetup& m) {
  m.trainer("trainer");
  m.states(2);
  m.xi_mean({0.1, 0.2});
  m.xi_w({1, 0, 0, 1});
  m.xi_m3({0.0, 0.0});
}
void Fill(wadc::msg::RolloutRequest& m) {
  m.worker("worker-1");
  m.rows(1);
  m.gain({1, 2, 3, 4});
}
void Fill(wadc::msg::RolloutResult& m) {
  m.worker("worker-1");
  m.diverged(true);
}
void Fill(wadc::msg::ScenarioRunRequest& m) {
  m.worker("worker-1");
  m.scenario_yaml("case: c.yaml\nhorizon_s: 1\n");
  m.case_id(1);
  m.gain_rows(1);
  m.gain({0.5, 0.5, 0.5, 0.5});
}
void Fill(wadc::msg::SweepCase& m) {
  m.case_id(1);
  m.case_yaml("name: x\n");
}
void Fill(wadc::msg::ScenarioRunResult& m) {
  m.worker("worker-1");
  m.error("none");
}

template <class Type>
Bytes Encoded() {
  Type type;
  auto* sample = static_cast<typename Type::type*>(type.createData());
  Fill(*sample);
  SerializedPayload_t payload(type.getSerializedSizeProvider(sample)());
  if (!type.serialize(sample, &payload))
    throw std::runtime_error(type.getName() + std::string(": not encoded"));
  type.deleteData(sample);
  return Bytes(payload.data, payload.data + payload.length);
}

template <std::size_t... I>
void WriteIdlSeeds(const fs::path& dir, std::index_sequence<I...>) {
  const auto one = [&dir](std::size_t index, const std::string& name, Bytes payload) {
    payload.insert(payload.begin(), static_cast<std::uint8_t>(index));
    Write(dir / (std::to_string(index) + "-" + name.substr(name.rfind(':') + 1) + ".bin"), payload);
  };
  (one(I, std::tuple_element_t<I, wadc::comm::WireTypes>().getName(),
       Encoded<std::tuple_element_t<I, wadc::comm::WireTypes>>()),
   ...);
}

Bytes PmuPayload(short generator, bool big_endian) {
  using PmuType = wadc::comm::Decoding<wadc::msg::PmuFramePubSubType>;
  Bytes payload = Encoded<PmuType>();
  if (big_endian) {  // the same sample, a big-endian CDR encapsulation (CDR_BE, 0x0000)
    payload[1] = 0x00;
    payload[4] = static_cast<std::uint8_t>(generator >> 8);
    payload[5] = static_cast<std::uint8_t>(generator);
  } else {
    payload[4] = static_cast<std::uint8_t>(generator);
    payload[5] = static_cast<std::uint8_t>(generator >> 8);
  }
  return payload;
}

void WriteRtpsSeeds(const fs::path& dir) {
  namespace w = wadc::fuzz::rtps;
  const Bytes g5 = PmuPayload(4, false);
  Write(dir / "data.bin",
        w::Message(w::kFirstWriter, {w::InfoTimestamp(), w::Data(w::kFirstWriter, g5, false)}));
  Write(dir / "data-inline-qos.bin",
        w::Message(w::kFirstWriter, {w::InfoTimestamp(), w::Data(w::kFirstWriter, g5, true)}));
  Write(
      dir / "data-big-endian.bin",
      w::Message(w::kFirstWriter, {w::Data(w::kFirstWriter, PmuPayload(11, true), false, false)}));
  Write(dir / "data-then-heartbeat.bin",
        w::Message(w::kFirstWriter,
                   {w::Data(w::kFirstWriter, g5, false), w::Heartbeat(w::kFirstWriter)}));
  Write(dir / "heartbeat.bin", w::Message(w::kFirstWriter, {w::Heartbeat(w::kFirstWriter)}));
  Write(dir / "gap.bin", w::Message(w::kFirstWriter, {w::Gap(w::kFirstWriter)}));
  Write(dir / "info-source-data.bin",
        w::Message(w::kForeignWriter, {w::InfoSource(w::kSecondWriter),
                                       w::Data(w::kSecondWriter, PmuPayload(15, false), true)}));
  Write(dir / "foreign-writer.bin",
        w::Message(w::kForeignWriter, {w::Data(w::kForeignWriter, g5, false)}));
}

// Two stations in `integer` or float format, one phasor, two analogs, a digital word.
wadc::c37118::Config C37118Config(bool integer) {
  namespace c = wadc::c37118;
  c::Config config;
  config.idcode = 1;
  config.data_rate = 100;
  for (std::uint16_t id : {1000, 1001}) {
    c::PmuConfig p;
    p.station = "G" + std::to_string(id);
    p.idcode = id;
    p.format = {!integer, true, !integer, !integer};
    p.phasors.push_back(
        {"V1", c::PhasorKind::kVoltage, c::PhasorComponent::kPositiveSequence, 4.0});
    p.analogs.push_back({"SPEED_DEV", c::AnalogKind::kPointOnWave, 1e-3});
    p.analogs.push_back({"EFD_DEV", c::AnalogKind::kPointOnWave, 1e-3});
    p.digital_names.assign(16, "D");
    config.pmus.push_back(p);
  }
  return config;
}

wadc::c37118::Bytes C37118Data(const wadc::c37118::Config& config, double time_s) {
  namespace c = wadc::c37118;
  c::DataFrame d;
  d.idcode = config.idcode;
  d.time = c::TimestampOf(time_s, config.time_base);
  for (std::size_t i = 0; i < config.pmus.size(); ++i) {
    c::PmuData p;
    p.phasors = {std::polar(2e5, 0.3)};
    p.freq_hz = 60.01;
    p.dfreq_hz_per_s = 0.1;
    p.analogs = {0.01, -0.2};
    p.digitals = {0x0001};
    d.pmus.push_back(p);
  }
  return c::EncodeData(config, d);
}

void WriteC37118Seeds(const fs::path& dir) {
  namespace c = wadc::c37118;
  const auto stream = [](std::initializer_list<Bytes> frames) {
    Bytes all;
    for (const Bytes& f : frames) all.insert(all.end(), f.begin(), f.end());
    return all;
  };
  for (bool integer : {false, true}) {
    const c::Config config = C37118Config(integer);
    const std::string format = integer ? "int16" : "float";
    Write(dir / ("cfg2-data-" + format + ".bin"),
          stream({c::EncodeConfig(config, c::FrameType::kConfig2), C37118Data(config, 1.0),
                  C37118Data(config, 1.01)}));
    Write(dir / ("cfg3-data-" + format + ".bin"),
          stream({c::EncodeConfig(config, c::FrameType::kConfig3), C37118Data(config, 2.0)}));
  }
  c::HeaderFrame header;
  header.text = "wadc-dds";
  Bytes commands = c::EncodeHeader(header);
  for (c::Command cmd : {c::Command::kSendConfig2, c::Command::kDataOn, c::Command::kDataOff}) {
    c::CommandFrame command;
    command.idcode = 1;
    command.command = cmd;
    const Bytes f = c::EncodeCommand(command);
    commands.insert(commands.end(), f.begin(), f.end());
  }
  Write(dir / "header-commands.bin", commands);
  Write(dir / "cfg1.bin", c::EncodeConfig(C37118Config(false), c::FrameType::kConfig1));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " OUT\n";
    return 2;
  }
  try {
    WriteIdlSeeds(fs::path(argv[1]) / "idl_samples",
                  std::make_index_sequence<std::tuple_size_v<wadc::comm::WireTypes>>());
    WriteRtpsSeeds(fs::path(argv[1]) / "rtps_datagram");
    WriteC37118Seeds(fs::path(argv[1]) / "c37118_frames");
  } catch (const std::exception& e) {
    std::cerr << argv[0] << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
