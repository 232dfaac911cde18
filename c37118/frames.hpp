// IEEE C37.118.2-2011 frames as plain data, their encoding and their parsing: the common
// header, configuration frames CFG-1, CFG-2 and CFG-3, the header frame, the command frame
// and data frames in either number format (IEEE 754 float or 16-bit integer). Written from
// the standard's tables (docs/c37118.md says which options are supported). No transport:
// the gateway puts the bytes on TCP (pmu_gateway/), frame_stream.hpp cuts a byte stream
// into frames. Every parse of bytes from outside either returns a value or throws
// FrameError with its kind, for the receiver to count; nothing else escapes.
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace wadc::c37118 {

using Bytes = std::vector<std::uint8_t>;
using ByteView = std::span<const std::uint8_t>;

// SYNC's frame type (bits 6-4 of its second byte).
enum class FrameType : std::uint8_t {
  kData = 0,
  kHeader = 1,
  kConfig1 = 2,
  kConfig2 = 3,
  kCommand = 4,
  kConfig3 = 5,
};

inline constexpr std::uint8_t kSyncByte = 0xAA;
inline constexpr std::uint8_t kVersion2011 = 2;  // SYNC bits 3-0
inline constexpr std::size_t kHeaderBytes = 14;  // SYNC, FRAMESIZE, IDCODE, SOC, FRACSEC
inline constexpr std::size_t kMinFrameBytes = kHeaderBytes + 2;  // and CHK

// Why a frame was refused, as a receiver counts it.
enum class FrameErrorKind {
  kTruncated,  // fewer bytes than a field or FRAMESIZE needs
  kBadSync,    // not 0xAA, or a frame type or version this codec does not know
  kBadSize,    // FRAMESIZE below the header, or not the size its content implies
  kBadCrc,     // CHK is not the CRC-CCITT of the frame
  kBadField,   // a field out of its range (a count, a name's length, a command)
  kMismatch,   // a data frame that does not fit the configuration it is read with
};

const char* KindName(FrameErrorKind kind);

class FrameError : public std::runtime_error {
 public:
  FrameError(FrameErrorKind kind, const std::string& what)
      : std::runtime_error(what), kind_(kind) {}
  FrameErrorKind kind() const { return kind_; }

 private:
  FrameErrorKind kind_;
};

// CRC-CCITT as the standard's CHK: polynomial 0x1021, initial value 0xFFFF, no reflection,
// no final XOR (check value of "123456789": 0x29B1).
std::uint16_t Crc16Ccitt(ByteView bytes);

// SOC and FRACSEC: seconds since 1970-01-01 UTC, and the fraction of a second in units of
// 1 / TIME_BASE with the message time quality in FRACSEC's top byte.
struct Timestamp {
  std::uint32_t soc = 0;
  std::uint32_t fraction = 0;     // 24 bits
  std::uint8_t time_quality = 0;  // leap-second flags (bits 6-4), quality code (bits 3-0)
};

// The time `seconds` (>= 0) as SOC and FRACSEC in units of 1 / time_base.
Timestamp TimestampOf(double seconds, std::uint32_t time_base);
double SecondsOf(const Timestamp& t, std::uint32_t time_base);

// What every frame starts with.
struct CommonHeader {
  FrameType type = FrameType::kData;
  std::uint8_t version = kVersion2011;
  std::uint16_t frame_size = 0;
  std::uint16_t idcode = 0;
  Timestamp time;
};

// The FORMAT word of a PMU's configuration.
struct NumberFormat {
  bool phasors_float = true;
  bool phasors_polar = true;
  bool analogs_float = true;
  bool freq_float = true;  // FREQ and DFREQ
};

enum class PhasorKind : std::uint8_t { kVoltage = 0, kCurrent = 1 };
// CFG-3's phasor component (PHSCALE byte 3, bits 2-0).
enum class PhasorComponent : std::uint8_t {
  kZeroSequence = 0,
  kPositiveSequence = 1,
  kNegativeSequence = 2,
  kPhaseA = 4,
  kPhaseB = 5,
  kPhaseC = 6,
};

struct PhasorChannel {
  std::string name;
  PhasorKind kind = PhasorKind::kVoltage;
  PhasorComponent component = PhasorComponent::kPositiveSequence;
  // Integer phasors: volts (amperes) per bit, PHUNIT's 24-bit factor times 1e-5 (CFG-1/2)
  // and PHSCALE's float scale factor (CFG-3).
  double scale_per_bit = 1e-5;
};

// ANUNIT's kind (its top byte).
enum class AnalogKind : std::uint8_t { kPointOnWave = 0, kRms = 1, kPeak = 2 };

struct AnalogChannel {
  std::string name;
  AnalogKind kind = AnalogKind::kPointOnWave;
  // Integer analogs: the value is raw * scale_per_bit; ANUNIT's signed 24-bit user-defined
  // scaling read as 1e-5 units per bit (CFG-1/2), ANSCALE's float scale factor (CFG-3).
  double scale_per_bit = 1e-5;
};

// One PMU (station) of a configuration frame.
struct PmuConfig {
  std::string station;  // CFG-1/2: 16 characters at most; CFG-3: 255
  std::uint16_t idcode = 0;
  NumberFormat format;
  std::vector<PhasorChannel> phasors;
  std::vector<AnalogChannel> analogs;
  std::vector<std::string> digital_names;  // 16 per digital status word
  bool nominal_50hz = false;               // FNOM: false is 60 Hz
  std::uint16_t change_count = 0;          // CFGCNT
  // CFG-3 only.
  std::array<std::uint8_t, 16> global_id{};  // G_PMU_ID
  float latitude_deg = 0.0F, longitude_deg = 0.0F, elevation_m = 0.0F;
  char service_class = 'M';         // SVC_CLASS: M or P
  std::int32_t window_us = 0;       // WINDOW
  std::int32_t group_delay_us = 0;  // GRP_DLY

  int digital_words() const { return static_cast<int>(digital_names.size() / 16); }
  double nominal_hz() const { return nominal_50hz ? 50.0 : 60.0; }
};

struct Config {
  std::uint16_t idcode = 0;  // the data stream's
  Timestamp time;
  std::uint32_t time_base = 1'000'000;  // 24 bits
  std::vector<PmuConfig> pmus;
  // DATA_RATE: > 0 frames per second, < 0 seconds per frame.
  std::int16_t data_rate = 0;
};

// STAT of one PMU's data block (bits 15-0).
namespace stat {
inline constexpr std::uint16_t kDataErrorMask = 0xC000;    // bits 15-14
inline constexpr std::uint16_t kPmuError = 0x4000;         // 01: PMU error, no data information
inline constexpr std::uint16_t kAbsentData = 0x8000;       // 10: test mode or absent data inserted
inline constexpr std::uint16_t kDoNotUse = 0xC000;         // 11: PMU error, do not use values
inline constexpr std::uint16_t kNotSynchronized = 0x2000;  // bit 13
inline constexpr std::uint16_t kSortedByArrival = 0x1000;  // bit 12
inline constexpr std::uint16_t kTrigger = 0x0800;          // bit 11
inline constexpr std::uint16_t kConfigChange = 0x0400;     // bit 10
inline constexpr std::uint16_t kDataModified = 0x0200;     // bit 9
}  // namespace stat

// One PMU's block of a data frame, in engineering units.
struct PmuData {
  std::uint16_t stat = 0;
  std::vector<std::complex<double>> phasors;  // volts or amperes, the network's angle (rad)
  double freq_hz = 0.0;                       // absolute
  double dfreq_hz_per_s = 0.0;                // ROCOF
  std::vector<double> analogs;
  std::vector<std::uint16_t> digitals;
};

struct DataFrame {
  std::uint16_t idcode = 0;
  Timestamp time;
  std::vector<PmuData> pmus;
};

// The command frame's CMD values.
enum class Command : std::uint16_t {
  kDataOff = 1,
  kDataOn = 2,
  kSendHeader = 3,
  kSendConfig1 = 4,
  kSendConfig2 = 5,
  kSendConfig3 = 6,
  kExtended = 8,
};

struct CommandFrame {
  std::uint16_t idcode = 0;  // the stream it is for
  Timestamp time;
  Command command = Command::kDataOff;
  Bytes extended;  // EXTFRAME, an even number of bytes
};

struct HeaderFrame {
  std::uint16_t idcode = 0;
  Timestamp time;
  std::string text;
};

// Encoding: each throws std::invalid_argument for a value the format cannot carry (a name
// too long, a count beyond a frame's 65535 bytes, a configuration frame type that is not
// one); data is encoded with the formats and scales of `config`, whose PMUs it must match.
Bytes EncodeConfig(const Config& config, FrameType type);
Bytes EncodeData(const Config& config, const DataFrame& data);
Bytes EncodeCommand(const CommandFrame& command);
Bytes EncodeHeader(const HeaderFrame& header);

// Parsing one whole frame (FRAMESIZE bytes, CHK included): checks SYNC, FRAMESIZE against
// the bytes and CHK, then the content. Throws FrameError.
CommonHeader ParseCommonHeader(ByteView frame);
Config ParseConfig(ByteView frame);
DataFrame ParseData(ByteView frame, const Config& config);
CommandFrame ParseCommand(ByteView frame);
HeaderFrame ParseHeader(ByteView frame);

// The size a data frame of `config` has: what ParseData requires.
std::size_t DataFrameBytes(const Config& config);

}  // namespace wadc::c37118
