#include "pmu_gateway/gateway.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "c37118/frames.hpp"
#include "comm/endpoints.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/io/atomic_file.hpp"
#include "pmu_gateway/c37118_client.hpp"
#include "pmu_gateway/c37118_server.hpp"
#include "pmu_gateway/pmu_stations.hpp"
#include "process/step_profile.hpp"

namespace wadc::gateway {
namespace {

namespace topic = comm::topic;
constexpr std::uint32_t kTimeBase = 1'000'000;  // FRACSEC in microseconds
// A step whose samples are not all in is sent with the missing ones absent once a sample
// this many steps newer arrived (realtime: a PMU that fell behind does not stall the rest).
constexpr int kMaxLagSteps = 10;

}  // namespace

class Gateway::Impl {
 public:
  explicit Impl(const Scenario& s)
      : s_(s),
        stations_(s),
        assembler_(stations_.generators(), kMaxLagSteps),
        servers_(OpenServers()),
        participant_("pmu_gateway", s.launch.domain_id, comm::RunProfileFiles(s), nullptr,
                     {s.launch.security_dir}),
        clock_(participant_, topic::kClock, topic::kClock) {
    waiter_.Attach(clock_);
    for (const Area& a : s.grid.areas) {
      pmu_.push_back(std::make_unique<comm::PmuReader>(participant_, topic::PmuOfArea(a.id),
                                                       comm::kWamsProfile));
      waiter_.Attach(*pmu_.back());
    }
  }

  void Serve() {
    while (!finished_ && !comm::StopRequested()) {
      // Frames wake it at once; the timeout bounds how long a command waits for an answer.
      waiter_.Wait(std::chrono::milliseconds(10));
      for (const msg::SimClock& c : clock_.Take()) OnClock(c);
      for (auto& reader : pmu_) {
        for (const msg::PmuFrame& f : reader->Take()) OnPmuFrame(f);
      }
      SendSteps(assembler_.Ready());
      for (auto& server : servers_) server->Poll(std::chrono::milliseconds(0));
    }
    SendSteps(assembler_.Ready(true));
    Drain();
  }

  void Finish(const std::string& run_dir) {
    nlohmann::json report = {
        {"steps_sent", steps_sent_}, {"samples_late", assembler_.late()}, {"run_end", reason_}};
    for (const auto& server : servers_) {
      const C37118Server::Counts& c = server->counts();
      nlohmann::json refused;
      for (std::size_t k = 0; k < c.refused.by_kind.size(); ++k) {
        refused[c37118::KindName(static_cast<c37118::FrameErrorKind>(k))] = c.refused.by_kind[k];
      }
      report["streams"].push_back({{"port", server->port()},
                                   {"connections", c.connections},
                                   {"commands", c.commands},
                                   {"commands_ignored", c.commands_ignored},
                                   {"data_frames_sent", c.data_frames_sent},
                                   {"frames_refused", refused}});
    }
    WriteFileAtomically(run_dir + "/pmu_gateway.json", report.dump(2) + "\n");
  }

 private:
  std::vector<std::unique_ptr<C37118Server>> OpenServers() {
    std::vector<std::unique_ptr<C37118Server>> servers;
    for (const C37118Stream& stream : s_.c37118.streams) {
      C37118Server::Replies replies;
      replies.config = [this, stream](c37118::FrameType type) {
        return c37118::EncodeConfig(stations_.ConfigOf(stream, Now()), type);
      };
      replies.header = [this, stream] {
        c37118::HeaderFrame h;
        h.idcode = static_cast<std::uint16_t>(stream.idcode);
        h.time = Now();
        h.text = stations_.HeaderText();
        return c37118::EncodeHeader(h);
      };
      servers.push_back(std::make_unique<C37118Server>(
          s_.c37118.address, stream.port, static_cast<std::uint16_t>(stream.idcode), replies));
      configs_.push_back(stations_.ConfigOf(stream, {}));
      spdlog::info("pmu_gateway: C37.118.2 stream {} ({}) on {}:{}", stream.idcode,
                   stream.integer ? "int16" : "float", s_.c37118.address, stream.port);
    }
    return servers;
  }

  bool Lockstep() const { return s_.launch.mode == LaunchOptions::TimeMode::kLockstep; }

  // Configuration and header frames are stamped with the run's clock: the newest step's
  // time (simulated in lockstep), the wall clock in realtime.
  c37118::Timestamp Now() const {
    return c37118::TimestampOf(Lockstep() ? newest_time_s_ : process::UnixSeconds(), kTimeBase);
  }

  void OnClock(const msg::SimClock& c) {
    if (c.phase() == msg::kRunFinished || c.phase() == msg::kRunAborted) {
      finished_ = true;
      reason_ = c.reason();
    }
  }

  // A step's time stamp: its simulated time in lockstep; in realtime the wall clock of the
  // run's step 0 (from the first frame: when it was sent less its simulated time) plus it.
  double StampOf(const msg::PmuFrame& f) {
    if (Lockstep()) return f.source_time_s();
    if (!wall_origin_s_) wall_origin_s_ = f.wall_time_s() - f.source_time_s();
    return *wall_origin_s_ + f.source_time_s();
  }

  void OnPmuFrame(const msg::PmuFrame& f) {
    const double stamp_s = StampOf(f);
    for (std::size_t i = 0; i < f.generators().size(); ++i) {
      GeneratorSample x;
      x.generator = f.generators()[i];
      x.step = f.step();
      x.time_s = stamp_s;
      if (f.state().size() < 4 * (i + 1) || f.bus_frequency_hz().size() <= i) break;
      for (int q = 0; q < 4; ++q) x.state[q] = f.state()[4 * i + q];
      x.bus_frequency_hz = f.bus_frequency_hz()[i];
      x.valid = i < f.valid().size() && f.valid()[i];
      assembler_.Add(x);
    }
    newest_time_s_ = std::max(newest_time_s_, stamp_s);
  }

  void SendSteps(const std::vector<StepSamples>& steps) {
    for (const StepSamples& step : steps) {
      c37118::DataFrame d;
      d.time = c37118::TimestampOf(step.time_s, kTimeBase);
      d.pmus = stations_.Measure(step);
      for (std::size_t k = 0; k < servers_.size(); ++k) {
        d.idcode = configs_[k].idcode;
        servers_[k]->SendData(c37118::EncodeData(configs_[k], d));
      }
      ++steps_sent_;
    }
  }

  // What is queued goes out before the connections close (at most a second).
  void Drain() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    for (auto& server : servers_) {
      while (server->Sending() && std::chrono::steady_clock::now() < until) {
        server->Poll(std::chrono::milliseconds(10));
      }
    }
  }

  const Scenario& s_;
  PmuStations stations_;
  StepAssembler assembler_;
  std::vector<c37118::Config> configs_;  // each server's, for its data frames
  std::vector<std::unique_ptr<C37118Server>> servers_;
  comm::Participant participant_;
  comm::ClockReader clock_;
  std::vector<std::unique_ptr<comm::PmuReader>> pmu_;
  comm::DataWaiter waiter_;
  bool finished_ = false;
  std::string reason_ = "stopped";
  double newest_time_s_ = 0.0;
  std::optional<double> wall_origin_s_;
  long steps_sent_ = 0;
};

namespace {

// One writer per area, as an area's PMUs send (PmuPublishers' kPerArea frames).
struct AreaWriters {
  AreaWriters(comm::Participant& participant, const Scenario& s) {
    for (const Area& a : s.grid.areas) {
      area_ids.push_back(a.id);
      writers.push_back(std::make_unique<comm::PmuWriter>(participant, topic::PmuOfArea(a.id),
                                                          comm::kWamsProfile));
    }
  }
  // Until every writer has a reader, at most `limit`: frames before that would be lost.
  void AwaitReaders(std::chrono::milliseconds limit) const {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until && !comm::StopRequested()) {
      if (std::all_of(writers.begin(), writers.end(), [](const auto& w) { return w->matched(); }))
        return;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void Publish(const Scenario& s, const std::vector<GeneratorSample>& samples) {
    for (std::size_t k = 0; k < writers.size(); ++k) {
      msg::PmuFrame f;
      f.stream(static_cast<int16_t>(-area_ids[k]));
      f.area(static_cast<int16_t>(area_ids[k]));
      for (const GeneratorSample& x : samples) {
        if (s.grid.AreaOfGenerator(x.generator) != area_ids[k]) continue;
        f.step(x.step);
        f.source_time_s(static_cast<double>(x.step) * s.step_s);
        f.generators().push_back(static_cast<int16_t>(x.generator));
        f.state().insert(f.state().end(), x.state.begin(), x.state.end());
        f.bus_frequency_hz().push_back(x.bus_frequency_hz);
        f.valid().push_back(x.valid);
      }
      if (f.generators().empty()) continue;
      f.wall_time_s(process::UnixSeconds());
      writers[k]->Write(f);
    }
  }
  std::vector<int> area_ids;
  std::vector<std::unique_ptr<comm::PmuWriter>> writers;
};

}  // namespace

void PublishStream(const Scenario& s, const Upstream& upstream, const std::string& run_dir) {
  comm::Participant participant("pmu_gateway", s.launch.domain_id, comm::RunProfileFiles(s),
                                nullptr, {s.launch.security_dir});
  AreaWriters out(participant, s);
  out.AwaitReaders(std::chrono::seconds(5));
  C37118Client in(upstream.host, upstream.port, upstream.idcode, std::chrono::seconds(30));
  PmuStations stations(s);
  const std::vector<int> generators = stations.GeneratorsOf(in.config());
  spdlog::info("pmu_gateway: reading {}:{} ({} stations), publishing its PMU frames", upstream.host,
               upstream.port, generators.size());
  const bool lockstep = s.launch.mode == LaunchOptions::TimeMode::kLockstep;
  std::optional<double> origin_s;  // realtime: the first frame's time is step 0
  long frames = 0;
  while (!in.ended() && !comm::StopRequested()) {
    const std::optional<c37118::DataFrame> d = in.Next(std::chrono::milliseconds(200));
    if (!d) continue;
    const double t = c37118::SecondsOf(d->time, in.config().time_base);
    if (!origin_s) origin_s = lockstep ? 0.0 : t;
    const long long step = std::llround((t - *origin_s) / s.step_s);
    out.Publish(s, stations.SamplesOf(*d, generators, step, t));
    ++frames;
  }
  nlohmann::json refused;
  for (std::size_t k = 0; k < in.refused().by_kind.size(); ++k) {
    refused[c37118::KindName(static_cast<c37118::FrameErrorKind>(k))] = in.refused().by_kind[k];
  }
  const nlohmann::json report = {{"upstream", upstream.host + ":" + std::to_string(upstream.port)},
                                 {"data_frames_published", frames},
                                 {"frames_refused", refused}};
  WriteFileAtomically(run_dir + "/pmu_gateway.json", report.dump(2) + "\n");
  for (const auto& w : out.writers) w->AwaitDelivery(std::chrono::seconds(2));
}

Gateway::Gateway(const Scenario& s) : impl_(std::make_unique<Impl>(s)) {}
Gateway::~Gateway() = default;
void Gateway::Serve() { impl_->Serve(); }
void Gateway::Finish(const std::string& run_dir) { impl_->Finish(run_dir); }

}  // namespace wadc::gateway
