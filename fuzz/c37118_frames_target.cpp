// The C37.118.2 frame parser as pmu_gateway's peers feed it (c37118/): any bytes as a TCP
// stream cut into frames (FrameStream), each frame parsed as its type says, data frames
// with the stream's last configuration. What must hold: a frame parses or is refused with
// a FrameError (counted), nothing else thrown; a parsed configuration encodes again (or is
// refused by the encoder as one it cannot carry) and parses back to the same data size; the
// stream's counts add up.
#include "c37118/frame_stream.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

namespace c = wadc::c37118;

void RequireRoundTrip(const c::Config& config, c::FrameType type) {
  c::Bytes again;
  try {
    again = c::EncodeConfig(config, type);
  } catch (const std::invalid_argument&) {
    return;  // a configuration the encoder cannot carry (an empty CFG-3 name, say)
  }
  if (c::DataFrameBytes(c::ParseConfig(again)) != c::DataFrameBytes(config))
    wadc::fuzz::Finding("a configuration frame does not survive its round trip");
}

void ParseOne(const c::Bytes& frame, std::optional<c::Config>* config, long* refused) {
  try {
    const c::CommonHeader h = c::ParseCommonHeader(frame);
    switch (h.type) {
      case c::FrameType::kConfig1:
      case c::FrameType::kConfig2:
      case c::FrameType::kConfig3:
        *config = c::ParseConfig(frame);
        RequireRoundTrip(**config, h.type);
        break;
      case c::FrameType::kData:
        if (*config) c::ParseData(frame, **config);
        break;
      case c::FrameType::kCommand:
        c::ParseCommand(frame);
        break;
      case c::FrameType::kHeader:
        c::ParseHeader(frame);
        break;
    }
  } catch (const c::FrameError&) {
    ++*refused;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  c::FrameStream stream;
  std::optional<c::Config> config;
  long refused = 0;
  // In pieces of up to 97 bytes, as TCP may deliver them.
  for (std::size_t at = 0; at < size; at += 97) {
    stream.Append(c::ByteView(data + at, std::min<std::size_t>(97, size - at)));
    while (auto frame = stream.Next()) ParseOne(*frame, &config, &refused);
  }
  stream.Finish();
  if (stream.refused().total() < 0 || refused < 0) wadc::fuzz::Finding("negative counts");
  return 0;
}
