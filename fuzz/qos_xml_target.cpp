// The QoS XML loaders on any text: the WAMS link profiles (comm/wams_profiles.cpp,
// ReadWamsProfiles, for the 68-bus case) and a process's profile file as
// comm/participant.cpp loads it (LoadProfiles, the participant profile, the topics'
// profiles). An input is links with finite delays and losses in range, or an InputError
// naming the file. Seeds: scenarios/qos/*.xml.
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/log/Log.hpp>

#include <filesystem>

#include "comm/participant.hpp"
#include "comm/wams_profiles.hpp"
#include "core/io/case.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

const wadc::Case& Ieee68() {
  static const wadc::Case c =
      wadc::LoadCase(std::string(WADC_SCENARIOS_DIR) + "/cases/ieee68.yaml");
  return c;
}

void RequireLinksInRange(const wadc::comm::WamsProfiles& p) {
  if (p.links.size() != Ieee68().generators.size())
    wadc::fuzz::Finding("not one link per generator");
  for (const wadc::LinkSpec& l : p.links) {
    if (!(l.min_delay_s >= 0 && l.min_delay_s <= l.max_delay_s && l.max_delay_s <= 10)) {
      wadc::fuzz::Finding("a link's delays out of [0, 10] s after a successful load");
    }
    if (!(l.loss_probability >= 0 && l.loss_probability < 1)) {
      wadc::fuzz::Finding("a link's loss out of [0, 1) after a successful load");
    }
  }
}

}  // namespace

// Fast DDS logs every XML error it meets: thousands of lines that say nothing a finding
// would not.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  eprosima::fastdds::dds::Log::ClearConsumers();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A file name of its own each time: LoadProfiles loads a file once per process.
  static long n = 0;
  const std::string file =
      (wadc::fuzz::ScratchDir() / ("qos-" + std::to_string(n++) + ".xml")).string();
  wadc::fuzz::WriteInput(file, data, size);
  wadc::comm::WamsProfiles links;
  if (wadc::fuzz::LoadsOrRejects(file, false,
                                 [&] { links = wadc::comm::ReadWamsProfiles(file, Ieee68()); })) {
    RequireLinksInRange(links);
  }
  wadc::fuzz::LoadsOrRejects(file, false, [&] {
    wadc::comm::ProfileEmulatesLinks({file});
    wadc::comm::RequireTopicProfiles(wadc::comm::RunTopics(), file);
  });
  // Forget this input's profiles: the next input's may carry the same names.
  eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
  std::filesystem::remove(file);
  return 0;
}
