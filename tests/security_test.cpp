// DDS Security between participants of this process (docs/security.md): a participant of
// another CA or without security never matches the secure ones, access control refuses the
// writers a role has no right to, and bad security files are named before Fast DDS runs.
// WADC_SECURITY_DIR and WADC_ROGUE_DIR are two folders of `wadc security init` for the same
// scenario (ctest's fixture security.folders): the same identities under two CAs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "comm/endpoints.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "test_paths.hpp"

namespace wadc {
namespace {

namespace fs = std::filesystem;
namespace topic = comm::topic;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::vector<std::string> Profiles() {
  return {test::SourcePath("scenarios/qos/participant-loopback.xml"),
          test::SourcePath("scenarios/qos/topics.xml"),
          test::SourcePath("scenarios/qos/wams-ideal.xml")};
}

comm::SecureIdentity Project() { return {WADC_SECURITY_DIR, ""}; }
comm::SecureIdentity Rogue() { return {WADC_ROGUE_DIR, ""}; }

bool Eventually(const std::function<bool()>& holds, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (!holds()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(50ms);
  }
  return true;
}

msg::AgentStatus StatusOf(const std::string& agent) {
  msg::AgentStatus s;
  s.agent(agent);
  s.state(msg::kAgentReady);
  return s;
}

// One side of the run's clock and status topics: grid_sim writes the clock and reads the
// statuses, every other process the reverse.
struct Peer {
  Peer(const std::string& name, int domain, const comm::SecureIdentity& security)
      : participant(name, domain, Profiles(), nullptr, security),
        clock(participant, topic::kClock, topic::kClock),
        status(participant, topic::kStatus, topic::kStatus) {}
  comm::Participant participant;
  comm::ClockReader clock;
  comm::StatusWriter status;
};

TEST(SecurityTest, RogueAndPlainParticipantsNeverMatchTheSecureRun) {
  const int domain = 61;
  comm::Participant grid("grid_sim", domain, Profiles(), nullptr, Project());
  comm::ClockWriter clock(grid, topic::kClock, topic::kClock);
  comm::StatusReader statuses(grid, topic::kStatus, topic::kStatus);
  Peer agent("area-1", domain, Project());
  Peer rogue("area-3", domain, Rogue());  // the same name, under another CA
  Peer plain("area-2", domain, {});
  ASSERT_TRUE(Eventually([&] { return clock.matched() == 1 && statuses.matched() == 1; }, 30s))
      << "the secure participants did not match each other";

  // Every peer says who it is and grid_sim ticks, for long enough that discovery and
  // authentication have been tried many times over (a 1 s lease announcement).
  long long step = 0;
  std::vector<msg::AgentStatus> heard;
  long ticks_taken = 0;
  for (const auto until = Clock::now() + 5s; Clock::now() < until; ++step) {
    msg::SimClock tick;
    tick.step(step);
    clock.Write(tick);
    for (Peer* p : {&agent, &rogue, &plain}) {
      msg::AgentStatus s = StatusOf(p->participant.name());
      p->status.Write(s);
    }
    ASSERT_EQ(rogue.clock.matched(), 0) << "a participant of another CA matched grid_sim's clock";
    ASSERT_EQ(plain.clock.matched(), 0)
        << "a participant without security matched grid_sim's clock";
    ASSERT_EQ(rogue.status.matched(), 0);
    ASSERT_EQ(plain.status.matched(), 0);
    ASSERT_EQ(statuses.matched(), 1);
    ASSERT_EQ(clock.matched(), 1);
    for (const msg::AgentStatus& s : statuses.Take()) heard.push_back(s);
    ticks_taken += static_cast<long>(agent.clock.Take().size());
    EXPECT_TRUE(rogue.clock.Take().empty());
    EXPECT_TRUE(plain.clock.Take().empty());
    std::this_thread::sleep_for(100ms);
  }
  // The secure run is unaffected: its reader has every tick, grid_sim only area-1's word.
  ASSERT_TRUE(Eventually(
      [&] {
        ticks_taken += static_cast<long>(agent.clock.Take().size());
        return ticks_taken == step;
      },
      5s))
      << ticks_taken << " of " << step << " ticks reached the secure agent";
  ASSERT_FALSE(heard.empty());
  for (const msg::AgentStatus& s : heard) EXPECT_EQ(s.agent(), "area-1");
}

template <class Endpoint>
void ExpectRefused(comm::Participant& p, const std::string& name, const std::string& profile) {
  EXPECT_THROW(Endpoint(p, name, profile), std::runtime_error)
      << p.name() << " was let create a " << name << " endpoint";
}

TEST(SecurityTest, AnAreaAgentWritesOnlyItsOwnAreasPmuStreamCommandsAndReport) {
  const int domain = 62;
  comm::Participant area3("area-3", domain, Profiles(), nullptr, Project());
  EXPECT_NO_THROW(comm::PmuWriter(area3, "wadc/wams/pmu/area-3", comm::kWamsProfile));
  EXPECT_NO_THROW(comm::CommandWriter(area3, "wadc/control/command/area-3", topic::kCommand));
  EXPECT_NO_THROW(comm::PmuReader(area3, "wadc/wams/pmu/area-1", comm::kWamsProfile));
  ExpectRefused<comm::PmuWriter>(area3, "wadc/wams/pmu/area-1", comm::kWamsProfile);
  ExpectRefused<comm::CommandWriter>(area3, "wadc/control/command/area-1", topic::kCommand);
  ExpectRefused<comm::CommandWriter>(area3, "wadc/control/command/vsc-V1", topic::kCommand);
  ExpectRefused<comm::MeasurementWriter>(area3, topic::kMeasurement, topic::kMeasurement);
  ExpectRefused<comm::ClockWriter>(area3, topic::kClock, topic::kClock);
  ExpectRefused<comm::PolicyWriter>(area3, topic::kPolicy, topic::kPolicy);
  EXPECT_NO_THROW(comm::ReportWriter(area3, topic::ReportOf("area-3"), topic::kReport));
  ExpectRefused<comm::ReportWriter>(area3, topic::ReportOf("area-1"), topic::kReport);
  ExpectRefused<comm::ReportReader>(area3, topic::ReportOf("area-1"), topic::kReport);
  // Not the profiles, not the topics: without security the same writers are made.
  comm::Participant plain("area-3", domain + 1, Profiles());
  EXPECT_NO_THROW(comm::PmuWriter(plain, "wadc/wams/pmu/area-1", comm::kWamsProfile));
  EXPECT_NO_THROW(comm::CommandWriter(plain, "wadc/control/command/area-1", topic::kCommand));
}

TEST(SecurityTest, AVscAgentWritesOnlyItsOwnCommandAndReport) {
  const int domain = 64;
  comm::Participant vsc("vsc-V2", domain, Profiles(), nullptr, Project());
  EXPECT_NO_THROW(comm::CommandWriter(vsc, "wadc/control/command/vsc-V2", topic::kCommand));
  ExpectRefused<comm::CommandWriter>(vsc, "wadc/control/command/vsc-V1", topic::kCommand);
  ExpectRefused<comm::PmuWriter>(vsc, "wadc/wams/pmu/area-1", comm::kWamsProfile);
  ExpectRefused<comm::ResultWriter>(vsc, topic::kTrainResult, topic::kTrainResult);
  EXPECT_NO_THROW(comm::ReportWriter(vsc, topic::ReportOf("vsc-V2"), topic::kReport));
  ExpectRefused<comm::ReportWriter>(vsc, topic::ReportOf("vsc-V1"), topic::kReport);
}

// A copy of the project's folder to spoil one file of.
fs::path CopyOfProject() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path copy =
      fs::temp_directory_path() / "wadc_tests" / (std::string("security.") + info->name());
  fs::remove_all(copy);
  fs::create_directories(copy.parent_path());
  fs::copy(WADC_SECURITY_DIR, copy, fs::copy_options::recursive);
  return copy;
}

std::string ErrorOfParticipant(const std::string& name, const fs::path& dir, int domain) {
  try {
    comm::Participant p(name, domain, Profiles(), nullptr, {dir.string(), ""});
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SecurityTest, AMissingOrSpoiledFileIsNamedWithWhatWasExpected) {
  const fs::path dir = CopyOfProject();
  fs::remove(dir / "identities/area-2/key.pem");
  EXPECT_PRED_FORMAT2(testing::IsSubstring, "identities/area-2/key.pem: missing",
                      ErrorOfParticipant("area-2", dir, 65));
  EXPECT_PRED_FORMAT2(testing::IsSubstring, "identities/pmu-G1/cert.pem: missing",
                      ErrorOfParticipant("pmu-G1", dir, 65));

  // Another CA's identity under the project's name.
  fs::copy_file(fs::path(WADC_ROGUE_DIR) / "identities/area-4/cert.pem",
                dir / "identities/area-4/cert.pem", fs::copy_options::overwrite_existing);
  EXPECT_PRED_FORMAT2(testing::IsSubstring,
                      "identities/area-4/cert.pem: expected a certificate signed by the CA",
                      ErrorOfParticipant("area-4", dir, 65));

  // One letter of the signed governance changed: the signature no longer verifies.
  std::string text;
  std::getline(std::ifstream(dir / "governance.p7s"), text, '\0');
  const std::size_t at = text.find("<rtps_protection_kind>NONE");
  ASSERT_NE(at, std::string::npos);
  text.replace(at + 22, 4, "SIGN");
  std::ofstream(dir / "governance.p7s") << text;
  EXPECT_PRED_FORMAT2(testing::IsSubstring, "governance.p7s: expected a document signed by the CA",
                      ErrorOfParticipant("area-5", dir, 65));
}

TEST(SecurityTest, PermissionsOfAnotherIdentityAreRefusedByFastDds) {
  const fs::path dir = CopyOfProject();
  fs::copy_file(dir / "identities/area-1/permissions.p7s",
                dir / "identities/area-3/permissions.p7s", fs::copy_options::overwrite_existing);
  EXPECT_PRED_FORMAT2(testing::IsSubstring, "area-3: Fast DDS refused the security files",
                      ErrorOfParticipant("area-3", dir, 66));
}

}  // namespace
}  // namespace wadc
