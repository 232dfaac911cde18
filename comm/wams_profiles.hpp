// The WAMS links as Fast DDS XML profiles (scenarios/qos/): the data_writer profile of SG
// i's PMU stream is "wams/pmu/<generator id>" where the file has one, else "wams/pmu". Its
// standard QoS carries the delay bound as latency_budget (which Fast DDS only matches and
// never acts on: the receiving side honours it), its properties the channel model:
//   wadc.channel.delay     "fixed" (h = latency_budget) or "uniform" (h ~ U[min, budget])
//   wadc.channel.delay_min_s  the lower bound of "uniform", default 0
//   wadc.channel.loss      packet-loss probability in [0, 1), default 0
//   wadc.channel.seed      of the delay draws and the losses; one value per file
// Read here without creating any participant, so `wadc simulate` uses the same numbers as
// the distributed run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/control/wams_channel.hpp"
#include "core/io/case.hpp"
#include "core/simulation/scenario.hpp"

namespace wadc::comm {

inline constexpr const char* kWamsProfile = "wams/pmu";

struct WamsProfiles {
  std::vector<LinkSpec> links;             // per SG, the case's order
  std::vector<std::string> profile_names;  // the data_writer profile each SG's link uses
  std::uint64_t seed = 0;
};

// Throws InputError naming the file, the profile and the property on anything malformed:
// XML Fast DDS cannot parse, no "wams/pmu" profile for some SG, a link profile naming no
// generator of the case, a negative or non-numeric delay, a loss outside [0, 1).
WamsProfiles ReadWamsProfiles(const std::string& xml_file, const Case& c);

// The profile name of SG `generator_id`'s link in a file that has `names` profiles.
std::string WamsProfileFor(const std::string& generator_id, const std::vector<std::string>& names);

// Fills s->channel.links and its seed from s->channel.qos_file (the scenario's
// `channel: {qos: FILE}`): what the profiles say, the draw left to DrawChannel.
void ResolveChannelProfiles(Scenario* s);

// The XML files a process of the scenario's run loads: the participant's (launch.participant,
// default scenarios/qos/participant-loopback.xml), the topics' (launch.topics, default
// scenarios/qos/topics.xml) and the links' (channel.qos, default wams-ideal.xml).
std::vector<std::string> RunProfileFiles(const Scenario& s);
// `file`, or when empty the shipped profile file `shipped` of scenarios/qos/.
std::string ProfileFileOr(const std::string& file, const std::string& shipped);
std::string LinkProfileFile(const Scenario& s);

// A copy of the link profile file `base` with a data_writer profile "wams/pmu/<id>" per SG
// of the case: the base's "wams/pmu" with the fixed delay delays_s[i] as its latency
// budget. A test scenario's links over DDS, with the base's reliability and loss.
void WriteFixedDelayProfiles(const std::string& base, const Case& c,
                             const std::vector<double>& delays_s, const std::string& out);

// LoadScenario plus the channel's profiles: what every process and `wadc simulate` read.
Scenario LoadRunScenario(const std::string& path);

}  // namespace wadc::comm
