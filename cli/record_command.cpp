// wadc record --domain D --out RUN.db3: every wadc topic of a domain into a recording
// (cli/recording.hpp, docs/record-replay.md), until a signal, --duration or, with
// --until-run-ends, a little after the run's clock says it ended.
#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/recording.hpp"
#include "comm/raw_samples.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/error.hpp"
#include "core/io/file_fingerprint.hpp"
#include "core/stopwatch.hpp"
#include "process/step_profile.hpp"

namespace wadc::cli {
namespace {

struct RecordRequest {
  int domain = 0;
  std::string out;
  std::string scenario;     // for the metadata and the run's profiles; empty: the shipped ones
  double duration_s = 0.0;  // 0: until a signal or the run's end
  bool until_run_ends = false;
};

// After the clock's last phase: the agents' last statuses and reports still come.
constexpr double kAfterRunEndS = 3.0;

// One recorded topic: its reader and its id in the recording.
struct RecordedReader {
  int topic_id = 0;
  std::string type;
  std::unique_ptr<comm::RawReader> reader;
};

std::string FileText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the scenario");
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> ProfileFiles(const RecordRequest& r, RecordingWriter* recording) {
  if (r.scenario.empty()) {
    return {comm::ProfileFileOr("", "participant-loopback.xml"),
            comm::ProfileFileOr("", "topics.xml"), comm::ProfileFileOr("", "wams-ideal.xml")};
  }
  const Scenario s = comm::LoadRunScenario(r.scenario);
  recording->SetMetadata("scenario_file", r.scenario);
  recording->SetMetadata("scenario_yaml", FileText(r.scenario));
  recording->SetMetadata("case_file", s.case_file);
  recording->SetMetadata("case_fnv1a64", FileFnv1a64({s.case_file}));
  return comm::RunProfileFiles(s);
}

// Whether a recorded clock sample says the run is over.
bool EndsRun(const RecordedReader& r, const comm::RawSample& sample) {
  if (r.type != "wadc::msg::SimClock") return false;
  msg::SimClock c;
  return comm::DecodeAs<msg::SimClock, msg::SimClockPubSubType>(sample.cdr, &c) &&
         (c.phase() == msg::kRunFinished || c.phase() == msg::kRunAborted);
}

class Recorder {
 public:
  explicit Recorder(const RecordRequest& r)
      : request_(r),
        recording_(r.out),
        participant_("recorder", r.domain, ProfileFiles(r, &recording_), nullptr, {}, &watch_) {
    recording_.SetMetadata("domain", std::to_string(r.domain));
    recording_.SetMetadata("started_unix_s", std::to_string(process::UnixSeconds()));
  }

  void Run() {
    const auto started = SteadyClock::now();
    std::optional<SteadyClock::time_point> run_ended;
    while (!comm::StopRequested()) {
      OpenNewTopics();
      waiter_.Wait(std::chrono::milliseconds(50));
      if (TakeAll() && !run_ended) run_ended = SteadyClock::now();
      if (request_.duration_s > 0 && SecondsSince(started) > request_.duration_s) break;
      if (request_.until_run_ends && run_ended && SecondsSince(*run_ended) > kAfterRunEndS) break;
    }
    recording_.Commit();
    spdlog::info("record: {} samples of {} topics in {}", recording_.messages(), readers_.size(),
                 request_.out);
  }

 private:
  // A reader for each wadc topic a writer offers that has none yet.
  void OpenNewTopics() {
    for (const comm::OfferedTopic& t : watch_.Take()) {
      if (t.name.rfind("wadc/", 0) != 0) continue;
      if (!comm::RawTypeOf(t.type_name)) {
        spdlog::warn("record: {}: type '{}' is no wadc wire type: not recorded", t.name,
                     t.type_name);
        continue;
      }
      RecordedReader& r = readers_.emplace_back();
      r.type = t.type_name;
      r.reader = std::make_unique<comm::RawReader>(participant_, t.name, t.type_name);
      r.topic_id = recording_.AddTopic(t.name, t.type_name, comm::ProfileOfTopic(t.name));
      waiter_.Attach(*r.reader);
      spdlog::info("record: {} ({})", t.name, t.type_name);
    }
  }

  // Records what arrived; true when a clock sample among it ended the run.
  bool TakeAll() {
    bool ended = false;
    for (RecordedReader& r : readers_) {
      for (const comm::RawSample& sample : r.reader->Take()) {
        recording_.Add(r.topic_id, sample);
        ended = ended || EndsRun(r, sample);
      }
    }
    return ended;
  }

  RecordRequest request_;
  RecordingWriter recording_;
  comm::TopicWatch watch_;  // before the participant, which reports to it from its start
  comm::Participant participant_;
  std::vector<RecordedReader> readers_;
  comm::DataWaiter waiter_;
};

}  // namespace

void AddRecordCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("record", "record every wadc topic of a DDS domain into SQLite");
  static RecordRequest request;
  cmd->add_option("--domain", request.domain, "DDS domain id")
      ->required()
      ->check(CLI::Range(0, 232));
  cmd->add_option("--out", request.out, "the recording, RUN.db3 (replaced)")->required();
  cmd->add_option("--scenario", request.scenario,
                  "the run's scenario: its text and case fingerprint go into the recording, "
                  "its profiles are the readers'");
  cmd->add_option("--duration", request.duration_s, "stop after this many seconds")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--until-run-ends", request.until_run_ends,
                "stop a few seconds after the run's clock says it finished or aborted");
  cmd->callback([] {
    comm::InstallStopHandlers();
    Recorder(request).Run();
  });
}

}  // namespace wadc::cli
