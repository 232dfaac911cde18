#include "c37118/frames.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace wadc::c37118 {
namespace {

constexpr std::size_t kNameBytes = 16;  // CFG-1/2's fixed-width names
constexpr std::size_t kMaxFrameBytes = std::numeric_limits<std::uint16_t>::max();
constexpr double kAngleUnitsPerRad = 1e4;  // integer phasor angles: rad * 10^4
constexpr double kFreqUnitsPerHz = 1e3;    // integer FREQ: mHz from nominal
constexpr double kDfreqUnitsPerHzS = 1e2;  // integer DFREQ: Hz/s * 100
constexpr double kUnitScale = 1e-5;        // PHUNIT, ANUNIT: 10^-5 units per bit
constexpr std::int16_t kAbsentInteger = std::numeric_limits<std::int16_t>::min();  // 0x8000

// Big-endian fields appended to a frame; Finish patches FRAMESIZE and appends CHK.
class Writer {
 public:
  Writer(FrameType type, std::uint16_t idcode, const Timestamp& time) {
    U8(kSyncByte);
    U8(static_cast<std::uint8_t>(static_cast<unsigned>(type) << 4 | kVersion2011));
    U16(0);  // FRAMESIZE, patched by Finish
    U16(idcode);
    U32(time.soc);
    U32(static_cast<std::uint32_t>(time.time_quality) << 24 | (time.fraction & 0xFFFFFF));
  }
  void U8(std::uint8_t v) { bytes_.push_back(v); }
  void U16(std::uint16_t v) {
    U8(static_cast<std::uint8_t>(v >> 8));
    U8(static_cast<std::uint8_t>(v));
  }
  void I16(std::int16_t v) { U16(static_cast<std::uint16_t>(v)); }
  void U32(std::uint32_t v) {
    U16(static_cast<std::uint16_t>(v >> 16));
    U16(static_cast<std::uint16_t>(v));
  }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void F32(double v) { U32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
  void Raw(ByteView v) { bytes_.insert(bytes_.end(), v.begin(), v.end()); }
  // A CFG-1/2 name: 16 bytes, padded with spaces.
  void FixedName(const std::string& name) {
    if (name.size() > kNameBytes) {
      throw std::invalid_argument("C37.118 name '" + name + "' is longer than 16 characters");
    }
    bytes_.insert(bytes_.end(), name.begin(), name.end());
    bytes_.insert(bytes_.end(), kNameBytes - name.size(), ' ');
  }
  // A CFG-3 name: its length in one byte, then its characters.
  void SizedName(const std::string& name) {
    if (name.empty() || name.size() > 255) {
      throw std::invalid_argument("C37.118 CFG-3 name '" + name + "' is not 1-255 characters");
    }
    U8(static_cast<std::uint8_t>(name.size()));
    bytes_.insert(bytes_.end(), name.begin(), name.end());
  }
  Bytes Finish() && {
    const std::size_t size = bytes_.size() + 2;
    if (size > kMaxFrameBytes) {
      throw std::invalid_argument("C37.118 frame of " + std::to_string(size) +
                                  " bytes: more than FRAMESIZE's 65535");
    }
    bytes_[2] = static_cast<std::uint8_t>(size >> 8);
    bytes_[3] = static_cast<std::uint8_t>(size);
    U16(Crc16Ccitt(bytes_));
    return std::move(bytes_);
  }

 private:
  Bytes bytes_;
};

// Big-endian fields read from a checked frame's content; reading past it is a truncation.
class Reader {
 public:
  explicit Reader(ByteView content) : bytes_(content) {}
  std::uint8_t U8() { return Take(1)[0]; }
  std::uint16_t U16() {
    const ByteView b = Take(2);
    return static_cast<std::uint16_t>(b[0] << 8 | b[1]);
  }
  std::int16_t I16() { return static_cast<std::int16_t>(U16()); }
  std::uint32_t U32() {
    const std::uint32_t high = U16();
    return high << 16 | U16();
  }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  float F32() { return std::bit_cast<float>(U32()); }
  ByteView Take(std::size_t n) {
    if (n > bytes_.size() - at_) {
      throw FrameError(FrameErrorKind::kTruncated,
                       "C37.118 frame ends " + std::to_string(n - (bytes_.size() - at_)) +
                           " bytes before a field does, at byte " + std::to_string(at_));
    }
    const ByteView b = bytes_.subspan(at_, n);
    at_ += n;
    return b;
  }
  std::string FixedName() {
    const ByteView b = Take(kNameBytes);
    std::string name(b.begin(), b.end());
    while (!name.empty() && (name.back() == ' ' || name.back() == '\0')) name.pop_back();
    return name;
  }
  std::string SizedName() {
    const ByteView b = Take(U8());
    return {b.begin(), b.end()};
  }
  // Everything read: a frame with bytes after its content has the wrong FRAMESIZE.
  void RequireEnd(const char* what) const {
    if (at_ != bytes_.size()) {
      throw FrameError(FrameErrorKind::kBadSize, std::string("C37.118 ") + what + ": " +
                                                     std::to_string(bytes_.size() - at_) +
                                                     " bytes beyond its content");
    }
  }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  ByteView bytes_;
  std::size_t at_ = 0;
};

// A frame's content (between the common header and CHK), once its header, size and CHK hold
// and its type is one of `types`.
ByteView CheckedContent(ByteView frame, std::initializer_list<FrameType> types,
                        CommonHeader* header) {
  *header = ParseCommonHeader(frame);
  if (std::find(types.begin(), types.end(), header->type) == types.end()) {
    throw FrameError(FrameErrorKind::kMismatch, "C37.118 frame of type " +
                                                    std::to_string(static_cast<int>(header->type)) +
                                                    " where another type was expected");
  }
  return frame.subspan(kHeaderBytes, frame.size() - kMinFrameBytes);
}

std::uint16_t FormatWord(const NumberFormat& f) {
  return static_cast<std::uint16_t>(f.freq_float << 3 | f.analogs_float << 2 |
                                    f.phasors_float << 1 | f.phasors_polar);
}

NumberFormat FormatOf(std::uint16_t word) {
  if (word & 0xFFF0) {
    throw FrameError(FrameErrorKind::kBadField,
                     "C37.118 FORMAT has its unused bits 15-4 set: " + std::to_string(word));
  }
  return {.phasors_float = (word & 2) != 0,
          .phasors_polar = (word & 1) != 0,
          .analogs_float = (word & 4) != 0,
          .freq_float = (word & 8) != 0};
}

std::uint16_t Count(std::size_t n, const char* what) {
  if (n > std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument(std::string("C37.118: ") + what + " beyond 65535");
  }
  return static_cast<std::uint16_t>(n);
}

std::int16_t Saturated16(double v) {
  if (std::isnan(v)) return kAbsentInteger;
  return static_cast<std::int16_t>(std::clamp(std::round(v), -32767.0, 32767.0));
}

std::uint16_t SaturatedUnsigned16(double v) {
  if (std::isnan(v)) return static_cast<std::uint16_t>(kAbsentInteger);
  return static_cast<std::uint16_t>(std::clamp(std::round(v), 0.0, 65535.0));
}

// PHUNIT's and ANUNIT's 24-bit factor from a scale in units per bit.
std::uint32_t Factor24(double scale_per_bit, bool is_signed) {
  const double factor = std::round(scale_per_bit / kUnitScale);
  const double low = is_signed ? -8388608.0 : 0.0;
  const double high = is_signed ? 8388607.0 : 16777215.0;
  if (!(factor >= low && factor <= high) || factor == 0.0) {
    throw std::invalid_argument("C37.118 conversion factor " + std::to_string(scale_per_bit) +
                                " per bit is not a nonzero 24-bit multiple of 1e-5");
  }
  return static_cast<std::uint32_t>(static_cast<std::int32_t>(factor)) & 0xFFFFFF;
}

double SignedFactor24(std::uint32_t word) {
  const std::uint32_t low = word & 0xFFFFFF;
  const auto value = static_cast<std::int32_t>(low & 0x800000 ? low | 0xFF000000 : low);
  return value * kUnitScale;
}

void WriteChannelCounts(Writer& w, const PmuConfig& p) {
  w.U16(Count(p.phasors.size(), "PHNMR"));
  w.U16(Count(p.analogs.size(), "ANNMR"));
  if (p.digital_names.size() % 16 != 0) {
    throw std::invalid_argument("C37.118 station " + p.station +
                                ": digital channel names not a multiple of 16");
  }
  w.U16(Count(p.digital_words(), "DGNMR"));
}

// CFG-1 and CFG-2: fixed-width names, PHUNIT, ANUNIT, DIGUNIT.
void WritePmuConfig12(Writer& w, const PmuConfig& p) {
  w.FixedName(p.station);
  w.U16(p.idcode);
  w.U16(FormatWord(p.format));
  WriteChannelCounts(w, p);
  for (const PhasorChannel& c : p.phasors) w.FixedName(c.name);
  for (const AnalogChannel& c : p.analogs) w.FixedName(c.name);
  for (const std::string& name : p.digital_names) w.FixedName(name);
  for (const PhasorChannel& c : p.phasors) {
    w.U32(static_cast<std::uint32_t>(c.kind) << 24 | Factor24(c.scale_per_bit, false));
  }
  for (const AnalogChannel& c : p.analogs) {
    w.U32(static_cast<std::uint32_t>(c.kind) << 24 | Factor24(c.scale_per_bit, true));
  }
  for (int d = 0; d < p.digital_words(); ++d) w.U32(0x0000FFFF);  // normal 0, all bits valid
  w.U16(p.nominal_50hz ? 1 : 0);
  w.U16(p.change_count);
}

// PHSCALE's phasor type byte: bit 3 current, bits 2-0 the component.
std::uint8_t PhasorTypeByte(const PhasorChannel& c) {
  return static_cast<std::uint8_t>(static_cast<unsigned>(c.kind) << 3 |
                                   static_cast<unsigned>(c.component));
}

// CFG-3: names with their length, PHSCALE, ANSCALE, the PMU's place and filter.
void WritePmuConfig3(Writer& w, const PmuConfig& p) {
  w.SizedName(p.station);
  w.U16(p.idcode);
  w.Raw(p.global_id);
  w.U16(FormatWord(p.format));
  WriteChannelCounts(w, p);
  for (const PhasorChannel& c : p.phasors) w.SizedName(c.name);
  for (const AnalogChannel& c : p.analogs) w.SizedName(c.name);
  for (const std::string& name : p.digital_names) w.SizedName(name);
  for (const PhasorChannel& c : p.phasors) {
    w.U16(0);  // no modification applied
    w.U8(PhasorTypeByte(c));
    w.U8(0);  // user designation
    w.F32(c.scale_per_bit);
    w.F32(0.0);  // angle adjustment
  }
  for (const AnalogChannel& c : p.analogs) {
    w.F32(c.scale_per_bit);
    w.F32(0.0);  // offset
  }
  for (int d = 0; d < p.digital_words(); ++d) w.U32(0x0000FFFF);
  w.F32(p.latitude_deg);
  w.F32(p.longitude_deg);
  w.F32(p.elevation_m);
  w.U8(static_cast<std::uint8_t>(p.service_class));
  w.I32(p.window_us);
  w.I32(p.group_delay_us);
  w.U16(p.nominal_50hz ? 1 : 0);
  w.U16(p.change_count);
}

void ReadChannelCounts(Reader& r, std::size_t* phasors, std::size_t* analogs,
                       std::size_t* digital_words) {
  *phasors = r.U16();
  *analogs = r.U16();
  *digital_words = r.U16();
}

// Names before the frame's end: a count beyond what the frame holds is refused by the
// reads, never allocated ahead.
template <class ReadName>
std::vector<std::string> ReadNames(std::size_t count, ReadName read_name) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < count; ++i) names.push_back(read_name());
  return names;
}

std::uint16_t ReadFnom(Reader& r) {
  const std::uint16_t fnom = r.U16();
  if (fnom & 0xFFFE) {
    throw FrameError(FrameErrorKind::kBadField, "C37.118 FNOM has bits 15-1 set");
  }
  return fnom;
}

PmuConfig ReadPmuConfig12(Reader& r) {
  PmuConfig p;
  p.station = r.FixedName();
  p.idcode = r.U16();
  p.format = FormatOf(r.U16());
  std::size_t phasors = 0, analogs = 0, words = 0;
  ReadChannelCounts(r, &phasors, &analogs, &words);
  const auto fixed = [&r] { return r.FixedName(); };
  for (std::string& name : ReadNames(phasors, fixed)) p.phasors.push_back({.name = name});
  for (std::string& name : ReadNames(analogs, fixed)) p.analogs.push_back({.name = name});
  p.digital_names = ReadNames(16 * words, fixed);
  for (PhasorChannel& c : p.phasors) {
    const std::uint32_t unit = r.U32();
    c.kind = unit >> 24 ? PhasorKind::kCurrent : PhasorKind::kVoltage;
    c.scale_per_bit = (unit & 0xFFFFFF) * kUnitScale;
  }
  for (AnalogChannel& c : p.analogs) {
    const std::uint32_t unit = r.U32();
    c.kind = static_cast<AnalogKind>(unit >> 24);
    c.scale_per_bit = SignedFactor24(unit);
  }
  r.Take(4 * words);  // DIGUNIT
  p.nominal_50hz = ReadFnom(r) != 0;
  p.change_count = r.U16();
  return p;
}

PmuConfig ReadPmuConfig3(Reader& r) {
  PmuConfig p;
  p.station = r.SizedName();
  p.idcode = r.U16();
  const ByteView id = r.Take(p.global_id.size());
  std::copy(id.begin(), id.end(), p.global_id.begin());
  p.format = FormatOf(r.U16());
  std::size_t phasors = 0, analogs = 0, words = 0;
  ReadChannelCounts(r, &phasors, &analogs, &words);
  const auto sized = [&r] { return r.SizedName(); };
  for (std::string& name : ReadNames(phasors, sized)) p.phasors.push_back({.name = name});
  for (std::string& name : ReadNames(analogs, sized)) p.analogs.push_back({.name = name});
  p.digital_names = ReadNames(16 * words, sized);
  for (PhasorChannel& c : p.phasors) {
    r.U16();  // modification flags
    const std::uint8_t type = r.U8();
    r.U8();  // user designation
    c.kind = type & 0x08 ? PhasorKind::kCurrent : PhasorKind::kVoltage;
    c.component = static_cast<PhasorComponent>(type & 0x07);
    c.scale_per_bit = r.F32();
    r.F32();  // angle adjustment
  }
  for (AnalogChannel& c : p.analogs) {
    c.scale_per_bit = r.F32();
    r.F32();  // offset
  }
  r.Take(4 * words);  // DIGUNIT
  p.latitude_deg = r.F32();
  p.longitude_deg = r.F32();
  p.elevation_m = r.F32();
  p.service_class = static_cast<char>(r.U8());
  p.window_us = r.I32();
  p.group_delay_us = r.I32();
  p.nominal_50hz = ReadFnom(r) != 0;
  p.change_count = r.U16();
  return p;
}

void WritePhasor(Writer& w, const NumberFormat& f, const PhasorChannel& c, std::complex<double> z) {
  if (f.phasors_float && f.phasors_polar) {
    w.F32(std::abs(z));
    w.F32(std::arg(z));
  } else if (f.phasors_float) {
    w.F32(z.real());
    w.F32(z.imag());
  } else if (f.phasors_polar) {
    w.U16(SaturatedUnsigned16(std::abs(z) / c.scale_per_bit));
    w.I16(Saturated16(std::arg(z) * kAngleUnitsPerRad));
  } else {
    w.I16(Saturated16(z.real() / c.scale_per_bit));
    w.I16(Saturated16(z.imag() / c.scale_per_bit));
  }
}

std::complex<double> ReadPhasor(Reader& r, const NumberFormat& f, const PhasorChannel& c) {
  if (f.phasors_float) {
    const double a = r.F32(), b = r.F32();
    return f.phasors_polar ? std::polar(a, b) : std::complex<double>(a, b);
  }
  if (f.phasors_polar) {
    const double magnitude = r.U16() * c.scale_per_bit;
    return std::polar(magnitude, r.I16() / kAngleUnitsPerRad);
  }
  const double re = r.I16() * c.scale_per_bit;
  return {re, r.I16() * c.scale_per_bit};
}

void RequireShape(const PmuConfig& c, const PmuData& d) {
  if (d.phasors.size() != c.phasors.size() || d.analogs.size() != c.analogs.size() ||
      d.digitals.size() != static_cast<std::size_t>(c.digital_words())) {
    throw std::invalid_argument("C37.118 data of station " + c.station +
                                ": channel counts differ from its configuration");
  }
}

void WritePmuData(Writer& w, const PmuConfig& c, const PmuData& d) {
  RequireShape(c, d);
  const NumberFormat& f = c.format;
  w.U16(d.stat);
  for (std::size_t i = 0; i < d.phasors.size(); ++i) WritePhasor(w, f, c.phasors[i], d.phasors[i]);
  if (f.freq_float) {
    w.F32(d.freq_hz);
    w.F32(d.dfreq_hz_per_s);
  } else {
    w.I16(Saturated16((d.freq_hz - c.nominal_hz()) * kFreqUnitsPerHz));
    w.I16(Saturated16(d.dfreq_hz_per_s * kDfreqUnitsPerHzS));
  }
  for (std::size_t i = 0; i < d.analogs.size(); ++i) {
    if (f.analogs_float) {
      w.F32(d.analogs[i]);
    } else {
      w.I16(Saturated16(d.analogs[i] / c.analogs[i].scale_per_bit));
    }
  }
  for (std::uint16_t word : d.digitals) w.U16(word);
}

PmuData ReadPmuData(Reader& r, const PmuConfig& c) {
  const NumberFormat& f = c.format;
  PmuData d;
  d.stat = r.U16();
  for (const PhasorChannel& p : c.phasors) d.phasors.push_back(ReadPhasor(r, f, p));
  if (f.freq_float) {
    d.freq_hz = r.F32();
    d.dfreq_hz_per_s = r.F32();
  } else {
    d.freq_hz = c.nominal_hz() + r.I16() / kFreqUnitsPerHz;
    d.dfreq_hz_per_s = r.I16() / kDfreqUnitsPerHzS;
  }
  for (const AnalogChannel& a : c.analogs) {
    d.analogs.push_back(f.analogs_float ? r.F32() : r.I16() * a.scale_per_bit);
  }
  for (int i = 0; i < c.digital_words(); ++i) d.digitals.push_back(r.U16());
  return d;
}

std::size_t PmuDataBytes(const PmuConfig& c) {
  const NumberFormat& f = c.format;
  return 2 + c.phasors.size() * (f.phasors_float ? 8 : 4) + (f.freq_float ? 8 : 4) +
         c.analogs.size() * (f.analogs_float ? 4 : 2) + 2 * c.digital_words();
}

Timestamp ReadTimestamp(ByteView b) {
  Reader r(b.subspan(6, 8));
  Timestamp t;
  t.soc = r.U32();
  const std::uint32_t fracsec = r.U32();
  t.time_quality = static_cast<std::uint8_t>(fracsec >> 24);
  t.fraction = fracsec & 0xFFFFFF;
  return t;
}

}  // namespace

const char* KindName(FrameErrorKind kind) {
  switch (kind) {
    case FrameErrorKind::kTruncated:
      return "truncated";
    case FrameErrorKind::kBadSync:
      return "bad_sync";
    case FrameErrorKind::kBadSize:
      return "bad_size";
    case FrameErrorKind::kBadCrc:
      return "bad_crc";
    case FrameErrorKind::kBadField:
      return "bad_field";
    case FrameErrorKind::kMismatch:
      return "config_mismatch";
  }
  return "unknown";
}

std::uint16_t Crc16Ccitt(ByteView bytes) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t byte : bytes) {
    crc ^= static_cast<std::uint16_t>(byte << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = static_cast<std::uint16_t>(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
    }
  }
  return crc;
}

Timestamp TimestampOf(double seconds, std::uint32_t time_base) {
  if (time_base == 0 || time_base > 0xFFFFFF) {
    throw std::invalid_argument("C37.118 TIME_BASE must be in [1, 2^24 - 1]");
  }
  const double ticks = std::round(seconds * time_base);
  if (!(ticks >= 0.0 && ticks < 4294967296.0 * time_base)) {
    throw std::invalid_argument("C37.118 time " + std::to_string(seconds) +
                                " s is outside SOC's range");
  }
  const auto whole = static_cast<std::uint64_t>(ticks);
  return {.soc = static_cast<std::uint32_t>(whole / time_base),
          .fraction = static_cast<std::uint32_t>(whole % time_base),
          .time_quality = 0};
}

double SecondsOf(const Timestamp& t, std::uint32_t time_base) {
  return t.soc + static_cast<double>(t.fraction) / time_base;
}

CommonHeader ParseCommonHeader(ByteView frame) {
  if (frame.size() < kMinFrameBytes) {
    throw FrameError(FrameErrorKind::kTruncated, "C37.118 frame of " +
                                                     std::to_string(frame.size()) +
                                                     " bytes: shorter than its header and CHK");
  }
  if (frame[0] != kSyncByte || (frame[1] & 0x80) != 0) {
    throw FrameError(FrameErrorKind::kBadSync, "C37.118 frame does not start with SYNC 0xAA");
  }
  CommonHeader h;
  const unsigned type = frame[1] >> 4 & 0x7;
  h.version = frame[1] & 0x0F;
  if (type > 5 || h.version < 1 || h.version > kVersion2011) {
    throw FrameError(FrameErrorKind::kBadSync, "C37.118 SYNC with frame type " +
                                                   std::to_string(type) + ", version " +
                                                   std::to_string(h.version));
  }
  h.type = static_cast<FrameType>(type);
  h.frame_size = static_cast<std::uint16_t>(frame[2] << 8 | frame[3]);
  if (h.frame_size != frame.size()) {
    throw FrameError(FrameErrorKind::kBadSize, "C37.118 FRAMESIZE " + std::to_string(h.frame_size) +
                                                   " for " + std::to_string(frame.size()) +
                                                   " bytes");
  }
  const std::uint16_t chk =
      static_cast<std::uint16_t>(frame[frame.size() - 2] << 8 | frame[frame.size() - 1]);
  if (Crc16Ccitt(frame.first(frame.size() - 2)) != chk) {
    throw FrameError(FrameErrorKind::kBadCrc, "C37.118 CHK does not match the frame's CRC");
  }
  h.idcode = static_cast<std::uint16_t>(frame[4] << 8 | frame[5]);
  h.time = ReadTimestamp(frame);
  return h;
}

Bytes EncodeConfig(const Config& config, FrameType type) {
  if (type != FrameType::kConfig1 && type != FrameType::kConfig2 && type != FrameType::kConfig3) {
    throw std::invalid_argument("C37.118: a configuration frame is CFG-1, CFG-2 or CFG-3");
  }
  Writer w(type, config.idcode, config.time);
  if (type == FrameType::kConfig3) w.U16(0);  // CONT_IDX: the only frame of the configuration
  if (config.time_base == 0 || config.time_base > 0xFFFFFF) {
    throw std::invalid_argument("C37.118 TIME_BASE must be in [1, 2^24 - 1]");
  }
  w.U32(config.time_base);
  w.U16(Count(config.pmus.size(), "NUM_PMU"));
  for (const PmuConfig& p : config.pmus) {
    if (type == FrameType::kConfig3) {
      WritePmuConfig3(w, p);
    } else {
      WritePmuConfig12(w, p);
    }
  }
  w.I16(config.data_rate);
  return std::move(w).Finish();
}

Config ParseConfig(ByteView frame) {
  CommonHeader h;
  Reader r(
      CheckedContent(frame, {FrameType::kConfig1, FrameType::kConfig2, FrameType::kConfig3}, &h));
  Config c;
  c.idcode = h.idcode;
  c.time = h.time;
  const bool cfg3 = h.type == FrameType::kConfig3;
  if (cfg3 && r.U16() != 0) {
    throw FrameError(FrameErrorKind::kBadField,
                     "C37.118 CFG-3 in several frames (CONT_IDX != 0) is not supported");
  }
  const std::uint32_t time_base = r.U32();
  c.time_base = time_base & 0xFFFFFF;
  if ((time_base >> 24) != 0 || c.time_base == 0) {
    throw FrameError(FrameErrorKind::kBadField,
                     "C37.118 TIME_BASE " + std::to_string(time_base) + " not in [1, 2^24 - 1]");
  }
  const std::size_t pmus = r.U16();
  for (std::size_t i = 0; i < pmus; ++i) {
    c.pmus.push_back(cfg3 ? ReadPmuConfig3(r) : ReadPmuConfig12(r));
  }
  c.data_rate = r.I16();
  r.RequireEnd("configuration frame");
  return c;
}

std::size_t DataFrameBytes(const Config& config) {
  std::size_t size = kMinFrameBytes;
  for (const PmuConfig& p : config.pmus) size += PmuDataBytes(p);
  return size;
}

Bytes EncodeData(const Config& config, const DataFrame& data) {
  if (data.pmus.size() != config.pmus.size()) {
    throw std::invalid_argument("C37.118 data frame with " + std::to_string(data.pmus.size()) +
                                " PMU blocks for a configuration of " +
                                std::to_string(config.pmus.size()));
  }
  Writer w(FrameType::kData, data.idcode, data.time);
  for (std::size_t i = 0; i < data.pmus.size(); ++i) WritePmuData(w, config.pmus[i], data.pmus[i]);
  return std::move(w).Finish();
}

DataFrame ParseData(ByteView frame, const Config& config) {
  CommonHeader h;
  Reader r(CheckedContent(frame, {FrameType::kData}, &h));
  if (h.idcode != config.idcode) {
    throw FrameError(FrameErrorKind::kMismatch,
                     "C37.118 data frame of stream " + std::to_string(h.idcode) +
                         " read with the configuration of stream " + std::to_string(config.idcode));
  }
  if (frame.size() != DataFrameBytes(config)) {
    throw FrameError(FrameErrorKind::kMismatch, "C37.118 data frame of " +
                                                    std::to_string(frame.size()) +
                                                    " bytes; its configuration makes " +
                                                    std::to_string(DataFrameBytes(config)));
  }
  DataFrame d;
  d.idcode = h.idcode;
  d.time = h.time;
  for (const PmuConfig& p : config.pmus) d.pmus.push_back(ReadPmuData(r, p));
  r.RequireEnd("data frame");
  return d;
}

Bytes EncodeCommand(const CommandFrame& command) {
  if (command.extended.size() % 2 != 0) {
    throw std::invalid_argument("C37.118 EXTFRAME must have an even number of bytes");
  }
  Writer w(FrameType::kCommand, command.idcode, command.time);
  w.U16(static_cast<std::uint16_t>(command.command));
  w.Raw(command.extended);
  return std::move(w).Finish();
}

CommandFrame ParseCommand(ByteView frame) {
  CommonHeader h;
  Reader r(CheckedContent(frame, {FrameType::kCommand}, &h));
  CommandFrame c;
  c.idcode = h.idcode;
  c.time = h.time;
  const std::uint16_t cmd = r.U16();
  if (cmd < 1 || cmd > 8 || cmd == 7) {
    throw FrameError(FrameErrorKind::kBadField,
                     "C37.118 command " + std::to_string(cmd) + " is not one of the standard's");
  }
  c.command = static_cast<Command>(cmd);
  const ByteView rest = r.Take(r.remaining());
  if (rest.size() % 2 != 0 || (!rest.empty() && c.command != Command::kExtended)) {
    throw FrameError(FrameErrorKind::kBadSize,
                     "C37.118 command frame with " + std::to_string(rest.size()) +
                         " bytes after CMD (only an extended frame carries any, in words)");
  }
  c.extended.assign(rest.begin(), rest.end());
  return c;
}

Bytes EncodeHeader(const HeaderFrame& header) {
  Writer w(FrameType::kHeader, header.idcode, header.time);
  w.Raw(ByteView(reinterpret_cast<const std::uint8_t*>(header.text.data()), header.text.size()));
  return std::move(w).Finish();
}

HeaderFrame ParseHeader(ByteView frame) {
  CommonHeader h;
  const ByteView text = CheckedContent(frame, {FrameType::kHeader}, &h);
  return {.idcode = h.idcode, .time = h.time, .text = std::string(text.begin(), text.end())};
}

}  // namespace wadc::c37118
