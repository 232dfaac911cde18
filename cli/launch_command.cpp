// wadc launch SCENARIO --out RUN: the scenario as a distributed run, one process per role
// (grid_sim, an area_agent per area, a vsc_agent per VSC), each started the documented way.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "cli/commands.hpp"
#include "cli/launch.hpp"
#include "cli/plots.hpp"
#include "cli/process_group.hpp"
#include "cli/run_summary.hpp"
#include "cli/shared_memory.hpp"
#include "comm/host_profile.hpp"
#include "comm/link_emulation.hpp"
#include "comm/participant.hpp"
#include "comm/security.hpp"
#include "comm/stop_signal.hpp"
#include "comm/wams_profiles.hpp"
#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/simulation/simulation.hpp"
#include "process/payload_checks.hpp"
#include "process/roles.hpp"
#include "process/run_app.hpp"
#include "process/run_report.hpp"
#include "process/step_profile.hpp"

namespace wadc::cli {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, false);
}

// The grid_sim's step count, redrawn in place on a terminal, a line per tenth elsewhere.
class ProgressLine {
 public:
  explicit ProgressLine(fs::path file) : file_(std::move(file)), tty_(isatty(STDERR_FILENO) != 0) {}

  void Update() {
    long done = 0, total = 0;
    std::ifstream(file_) >> done >> total;
    if (total <= 0 || done == shown_) return;
    if (!tty_ && done * 10 / total == shown_ * 10 / total) return;
    shown_ = done;
    const int width = 30;
    const int filled = static_cast<int>(width * done / total);
    fmt::print(stderr, "{}[{}{}] step {}/{}{}", tty_ ? "\r" : "", std::string(filled, '#'),
               std::string(width - filled, '.'), done, total, tty_ ? "" : "\n");
  }

  void Finish() const {
    if (tty_ && shown_ > 0) fmt::print(stderr, "\n");
  }

 private:
  fs::path file_;
  bool tty_;
  long shown_ = 0;
};

// `--participant` for the processes of `host`: its profile (comm/host_profile.hpp), written
// into the run folder, with the links emulated in the transport where the scenario's
// participant profile asks for it (`emulate`).
std::vector<std::string> HostParticipant(const Scenario& s, const LaunchHost& host,
                                         const fs::path& out, bool emulate) {
  const fs::path profile = out / ("participant-" + host.name + ".xml");
  WriteFileAtomically(profile.string(),
                      comm::HostParticipantProfile(s.launch.hosts, host, emulate));
  return {"--participant", fs::absolute(profile).string()};
}

// A host without grid_sim: its processes' exit codes; grid_sim's host writes the summary.
int HostEnded(const LaunchHost& host, const std::map<std::string, int>& codes) {
  int code = 0;
  std::vector<std::string> ended;
  for (const auto& [name, c] : codes) {
    ended.push_back(fmt::format("{} {}", name, c));
    if (c != 0 && code == 0) code = c;
  }
  fmt::print("launch: host {}: {} (exit codes); the summary is grid_sim's host's\n", host.name,
             fmt::join(ended, ", "));
  if (comm::StopRequested()) return 130;
  return code;
}

}  // namespace

std::string ProgramPath(const std::string& program) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const fs::path path = self.parent_path() / program;
  if (!fs::exists(path))
    throw std::runtime_error("launch: " + path.string() + " is missing (build it)");
  return path.string();
}

std::vector<std::string> SecureArguments(const std::string& secure_dir,
                                         const std::vector<std::string>& identities) {
  if (secure_dir.empty()) return {};
  for (const std::string& identity : identities) {
    comm::CheckSecurityFiles(comm::SecurityFilesOf(secure_dir, identity));
  }
  return {"--secure", fs::absolute(secure_dir).string()};
}

namespace {

using ExitCodes = std::map<std::string, int>;

// What a launch of one distributed run starts, checked before any process starts.
struct LaunchPlan {
  Scenario scenario;
  std::vector<process::AgentSpec> agents;
  std::vector<std::string> secure;  // `--secure DIR`, or none
  std::optional<LaunchHost> host;   // this host's processes only; none: every process, here
  int domain = 0;
  fs::path out;
  bool links_in_transport = false;

  bool Here(const std::string& process) const {
    return !host || std::find(host->processes.begin(), host->processes.end(), process) !=
                        host->processes.end();
  }
};

struct LaunchTimes {
  std::chrono::steady_clock::time_point launched;
  double launched_unix_s = 0.0;
  double ended_unix_s = 0.0;
  double wall_s = 0.0;  // from before the first process started until the last ended
};

// What the processes wrote of the run: the agents' reports (null where none could be read,
// those agents in `unreported`) and grid_sim's.
struct RunReports {
  std::vector<nlohmann::json> agents;
  std::vector<std::string> unreported;
  nlohmann::json grid;
};

// Everything a process would reject is rejected here first.
LaunchPlan CheckLaunch(const LaunchRequest& r, Scenario s) {
  for (const std::string& f : comm::RunProfileFiles(s)) comm::LoadProfiles(f);
  comm::RequireTopicProfiles(comm::RunTopics(),
                             comm::ProfileFileOr(s.launch.topics_file, "topics.xml"));
  LaunchPlan p;
  p.links_in_transport = comm::TransportLinks(s) != nullptr;
  RequireWamsPattern(FullGain(s), s.grid, s.gain_file.empty() ? s.file : s.gain_file);
  p.agents = process::AllAgents(s);
  std::vector<std::string> identities = {"grid_sim"};
  for (const process::AgentSpec& a : p.agents) identities.push_back(a.name);
  p.secure = SecureArguments(r.secure, identities);
  if (s.has_c37118 && !r.secure.empty()) {
    throw InputError(r.scenario + ": c37118: pmu_gateway has no identity in a secure run " +
                     "(docs/c37118.md); remove the section or --secure");
  }
  if (s.launch.record && !r.secure.empty()) {
    throw InputError(r.scenario + ": launch.record: the recorder has no identity in a secure " +
                     "run (docs/record-replay.md); remove it or --secure");
  }
  process::RequireHostsCoverRun(s);
  if (!r.host.empty()) p.host = process::HostNamed(s, r.host);
  if (p.host) {
    if (const std::string warning = PlainAcrossHostsWarning(*p.host, !r.secure.empty());
        !warning.empty())
      spdlog::warn("launch: {}", warning);
  }
  p.domain = r.domain >= 0 ? r.domain : s.launch.domain_id;
  p.out = r.out;
  p.scenario = std::move(s);
  return p;
}

// Makes the run folder and removes what an earlier run left in it that would pass for this
// run's: the progress and grid_sim's report where grid_sim runs, the reports of the agents of
// this host, and on grid_sim's, which gathers them all, every one.
void PrepareRunFolder(const LaunchPlan& p) {
  fs::create_directories(p.out / "logs");
  const bool grid_here = p.Here("grid_sim");
  if (grid_here) fs::remove(p.out / "progress");
  for (const process::AgentSpec& a : p.agents) {
    if (grid_here || p.Here(a.name)) fs::remove(process::AgentReportPath(p.out.string(), a.name));
  }
  if (grid_here) fs::remove(p.out / "grid_sim.json");
}

// The arguments every process takes after its program: the scenario, the run folder, the
// domain, security, and on one host of several its participant profile.
std::vector<std::string> CommonArguments(const LaunchRequest& r, const LaunchPlan& p) {
  std::vector<std::string> common = {r.scenario, "--run-dir", p.out.string(), "--domain",
                                     std::to_string(p.domain)};
  common.insert(common.end(), p.secure.begin(), p.secure.end());
  if (p.host) {
    const std::vector<std::string> participant =
        HostParticipant(p.scenario, *p.host, p.out, p.links_in_transport);
    common.insert(common.end(), participant.begin(), participant.end());
  }
  return common;
}

// Starts this host's agents, then grid_sim if it is here, each logging into logs/.
void StartProcesses(const LaunchRequest& r, const LaunchPlan& p,
                    const std::vector<std::string>& common, ProcessGroup& group) {
  const auto command = [&](std::vector<std::string> argv) {
    argv[0] = ProgramPath(argv[0]);
    argv.insert(argv.begin() + 1, common.begin(), common.end());
    return argv;
  };
  const fs::path logs = p.out / "logs";
  // The C37.118 gateway first, on grid_sim's host: its servers listen before the run starts.
  if (p.scenario.has_c37118 && p.Here("grid_sim")) {
    group.Start("pmu_gateway", command({"pmu_gateway"}), (logs / "pmu_gateway.log").string());
  }
  // The recorder too, before the agents: it reads what they write from the start.
  if (p.scenario.launch.record && p.Here("grid_sim")) {
    group.Start("recorder",
                {ProgramPath("wadc"), "record", "--domain", std::to_string(p.domain), "--out",
                 (p.out / "record.db3").string(), "--scenario", r.scenario, "--until-run-ends"},
                (logs / "recorder.log").string());
  }
  for (const process::AgentSpec& a : p.agents) {
    if (p.Here(a.name)) {
      group.Start(a.name, command(a.command), (logs / (a.name + ".log")).string());
    }
  }
  if (p.Here("grid_sim")) {
    group.Start("grid_sim", command({"grid_sim"}), (logs / "grid_sim.log").string());
  }
  const char* const security = r.secure.empty() ? "" : " with DDS Security";
  if (!p.host) {
    spdlog::info("launch: grid_sim and {} agents on DDS domain {}{}; logs in {}", p.agents.size(),
                 p.domain, security, logs.string());
  } else {
    spdlog::info("launch: host {} ({}): {} on DDS domain {}{}; logs in {}", p.host->name,
                 p.host->address, fmt::join(p.host->processes, ", "), p.domain, security,
                 logs.string());
  }
}

// The host of grid_sim waits for it, as a launch on one host does; another host for its own
// processes, which end with the run. Returns grid_sim's exit code (-1: it did not end).
int WaitForRun(const LaunchPlan& p, ProcessGroup& group, ExitCodes& codes) {
  const bool grid_here = p.Here("grid_sim");
  ProgressLine progress(p.out / "progress");
  int grid_code = -1;
  while (grid_here ? grid_code < 0 : group.running() > 0) {
    for (const ProcessGroup::Exit& e : group.Reap()) {
      codes[e.name] = e.code;
      if (e.name == "grid_sim")
        grid_code = e.code;
      else if (e.code != 0)
        spdlog::warn("launch: {} ended with {} (see its log)", e.name, e.code);
    }
    if (comm::StopRequested()) {
      spdlog::warn("launch: interrupted: stopping every process");
      break;
    }
    progress.Update();
    // Polled, not waited for: the progress line and a stop request need the loop too. 20 ms
    // keeps the launch's end near grid_sim's.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  progress.Finish();
  return grid_code;
}

// The agents end on grid_sim's last clock: gives them time to write their reports, then
// stops whatever still runs.
void StopProcesses(ProcessGroup& group, ExitCodes& codes) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (group.running() > 0 && std::chrono::steady_clock::now() < deadline &&
         !comm::StopRequested()) {
    for (const ProcessGroup::Exit& e : group.Reap()) codes[e.name] = e.code;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  group.StopAll(3.0);
  for (const ProcessGroup::Exit& e : group.exits()) codes[e.name] = e.code;
}

RunReports ReadReports(const LaunchPlan& p) {
  RunReports reports;
  for (const process::AgentSpec& a : p.agents) {
    const std::string file = process::AgentReportPath(p.out.string(), a.name);
    nlohmann::json& report = reports.agents.emplace_back(ReadJson(file));
    if (!report.is_object()) {
      reports.unreported.push_back(a.name);
    } else if (const std::string why = UnreadableBecause(report); !why.empty()) {
      spdlog::warn("launch: {}: not a report this summary can read ({}): left out", file, why);
      report = nullptr;
      reports.unreported.push_back(a.name);
    }
  }
  reports.grid = ReadJson(p.out / "grid_sim.json");
  return reports;
}

// What the payload checks refused (process/payload_checks.hpp), per topic and reason, summed
// over grid_sim and the agents.
nlohmann::json Refusals(const RunReports& reports) {
  std::vector<nlohmann::json> refused;
  for (const nlohmann::json& r : reports.agents) {
    if (r.is_object()) refused.push_back(r.value("refused", nlohmann::json::object()));
  }
  if (reports.grid.is_object())
    refused.push_back(reports.grid.value("refused", nlohmann::json::object()));
  return process::SumRefusals(refused);
}

// Whether the run is the in-process one: grid_sim applied every step's command (its
// "equivalent"), and every actuator had every sample its steps wait for (no link taken down).
bool Equivalent(const nlohmann::json& grid, const RunReports& reports) {
  if (!grid.is_object() || !grid.value("equivalent", false) || !reports.unreported.empty())
    return false;
  for (const nlohmann::json& report : reports.agents) {
    for (const nlohmann::json& actuator : report.value("actuators", nlohmann::json::array())) {
      for (const nlohmann::json& link : actuator["links"]) {
        if (link.value("steps_link_down", 0L) > 0) return false;
      }
    }
  }
  return true;
}

// summary.json: the run's figures over every process, its exit codes and grid_sim's report.
nlohmann::json Summary(const LaunchRequest& r, const LaunchPlan& p, const RunReports& reports,
                       const ExitCodes& codes, const LaunchTimes& times) {
  const nlohmann::json& grid = reports.grid;
  // DDS traffic: every message written, by every process, over the stepping's wall time.
  long written = 0, taken = 0;
  nlohmann::json memory = nlohmann::json::object();
  for (std::size_t a = 0; a < p.agents.size(); ++a) {
    const nlohmann::json& report = reports.agents[a];
    if (!report.is_object()) continue;
    written += report.value("messages_written", 0L);
    taken += report.value("messages_taken", 0L);
    memory[p.agents[a].name] = report.value("peak_rss_kib", 0L);
  }
  if (grid.is_object()) {
    written += grid.value("messages_written", 0L);
    taken += grid.value("messages_taken", 0L);
    memory["grid_sim"] = grid.value("peak_rss_kib", 0L);
  }
  const double wall_s = grid.is_object() ? grid.value("wall_s", 0.0) : 0.0;
  const long steps = grid.is_object() ? grid.value("steps", 0L) : 0L;
  const std::vector<nlohmann::json>& agents = reports.agents;
  return {{"scenario", r.scenario},
          {"equivalent", Equivalent(grid, reports)},
          {"domain", p.domain},
          {"secure", !r.secure.empty()},
          {"host", r.host},
          {"reports_missing", reports.unreported},
          {"wams", process::TamperingJson(WamsTotals(agents))},
          {"refused", Refusals(reports)},
          {"launch_wall_s", times.wall_s},
          {"outside_steps_s", times.wall_s - wall_s},
          {"timeline_s", Timeline(grid, times.launched_unix_s, times.ended_unix_s)},
          {"messages_written", written},
          {"messages_taken", taken},
          {"deliveries_per_step", steps > 0 ? static_cast<double>(taken) / steps : 0.0},
          {"agents_step_profile", MeanProfile(agents)},
          {"cpu", CpuPerStep(grid, agents)},
          {"messages_written_per_s", wall_s > 0 ? written / wall_s : 0.0},
          {"messages_taken_per_s", wall_s > 0 ? taken / wall_s : 0.0},
          {"peak_rss_kib", memory},
          {"exit_codes", codes},
          {"links", LinkSummary(agents)},
          {"grid_sim", grid}};
}

// The console lines of grid_sim's report and the summary.
void PrintGridSimLines(const LaunchPlan& p, const RunReports& reports,
                       const nlohmann::json& summary) {
  const nlohmann::json& grid = reports.grid;
  const nlohmann::json& m = grid["measures"];
  fmt::print("launch: {} steps in {:.2f} s wall ({:.3f} ms per step), {} deadline misses\n",
             grid["steps"].get<long>(), grid["wall_s"].get<double>(),
             grid["wall_per_step_ms"].get<double>(), grid["deadline_misses"].size());
  fmt::print("        R0 {:.6g} (state cost {:.6g}), MSFD {:.4g} Hz^2, max |df| {:.4g} Hz\n",
             m["r0"].get<double>(), m["state_cost"].get<double>(), m["msfd_hz2"].get<double>(),
             m["max_frequency_deviation_hz"].get<double>());
  fmt::print("        {}\n", process::ModeSeenLine(m));
  fmt::print("        links (delay s, loss %): {}\n", LinkLine(summary["links"], p.scenario.grid));
  if (const std::string wams = process::TamperingLine(WamsTotals(reports.agents)); !wams.empty()) {
    fmt::print("        {}\n", wams);
  }
  if (const std::string refused = process::RefusalLine(summary["refused"]); !refused.empty()) {
    fmt::print("        {}\n", refused);
  }
  fmt::print(
      "        {:.2f} s outside the steps (start, discovery, ready, stop); {:.1f} "
      "deliveries a step\n",
      summary["outside_steps_s"].get<double>(), summary["deliveries_per_step"].get<double>());
  if (!summary["timeline_s"].empty()) {
    const nlohmann::json& tl = summary["timeline_s"];
    fmt::print(
        "        start-up: grid_sim up {:.2f} s, agents ready {:.2f} s, first step {:.2f} s "
        "after the launch; the last process ended {:.2f} s after the last step\n",
        tl["grid_sim_up"].get<double>(), tl["agents_ready"].get<double>(),
        tl["steps_began"].get<double>(), tl["stop"].get<double>());
  }
  if (grid.contains("step_profile")) {
    fmt::print("        grid_sim: {}\n", process::ProfileLine(grid["step_profile"]));
    fmt::print("        agents (mean): {}\n", process::ProfileLine(summary["agents_step_profile"]));
    const nlohmann::json& cpu = summary["cpu"];
    fmt::print(
        "        CPU: {:.3f} ms a step in all processes (grid_sim {:.3f}, agents {:.3f}), "
        "{:.1f} context switches a step: on {} cores no step can take less than {:.3f} ms\n",
        cpu["all_ms_per_step"].get<double>(), cpu["grid_sim_ms_per_step"].get<double>(),
        cpu["agents_ms_per_step"].get<double>(), cpu["context_switches_per_step"].get<double>(),
        cpu["cores"].get<unsigned>(), cpu["least_wall_ms_per_step"].get<double>());
  }
  if (!grid["failure"].get<std::string>().empty()) {
    fmt::print("        ended early: {}\n", grid["failure"].get<std::string>());
  }
  if (p.scenario.launch.strict()) {
    fmt::print("        strict lockstep: {} ({} clock holds)\n",
               summary["equivalent"].get<bool>() ? "equivalent to the in-process run"
                                                 : "NOT equivalent to the in-process run",
               grid.value("clock_holds", nlohmann::json::array()).size());
  }
}

// On grid_sim's host: summary.json, the plot, and the console lines. Returns whether the run
// is the in-process one (summary.json's "equivalent").
bool Summarise(const LaunchRequest& r, const LaunchPlan& p, const ExitCodes& codes,
               const LaunchTimes& times) {
  const RunReports reports = ReadReports(p);
  const nlohmann::json summary = Summary(r, p, reports, codes, times);
  WriteFileAtomically((p.out / "summary.json").string(), summary.dump(2) + "\n");
  if (r.plot && fs::exists(p.out / "trajectory.csv")) {
    PlotFrequencies((p.out / "trajectory.csv").string(), (p.out / "frequency.png").string(),
                    fs::path(r.scenario).filename().string() + " (distributed)");
  }
  if (reports.grid.is_object()) PrintGridSimLines(p, reports, summary);
  if (!reports.unreported.empty()) {
    fmt::print(
        "        no report from {}: none written here or sent to grid_sim, or one the "
        "summary cannot read (see their logs)\n",
        fmt::join(reports.unreported, ", "));
  }
  fmt::print("        wrote {}\n", (p.out / "summary.json").string());
  return summary["equivalent"].get<bool>();
}

}  // namespace

std::string PlainAcrossHostsWarning(const LaunchHost& host, bool secure) {
  in_addr parsed{};
  const bool loopback =
      inet_pton(AF_INET, host.address.c_str(), &parsed) == 1 && (ntohl(parsed.s_addr) >> 24) == 127;
  if (secure || loopback) return "";
  return fmt::format(
      "host {} is at {} without --secure: anyone on that network can join the run's DDS "
      "domain, read every topic and write commands and PMU frames (the payload checks refuse "
      "what no agent may send, not a well-formed sample in an agent's name); see "
      "docs/security.md",
      host.name, host.address);
}

// `wadc launch`'s exit code for a strict lockstep run that ended whole but not equivalent to
// the in-process one (a command dropped: grid_sim.json's deadline_misses).
constexpr int kNotEquivalent = 5;

int RunLaunch(const LaunchRequest& r) {
  Scenario s = comm::LoadRunScenario(r.scenario);
  if (s.has_train && !r.host.empty()) {
    throw InputError(r.scenario + ": --host " + r.host +
                     ": a scenario with a train section runs on one host");
  }
  if (s.has_train) return RunTrainingLaunch(r, s);
  const LaunchPlan plan = CheckLaunch(r, std::move(s));
  PrepareRunFolder(plan);
  comm::InstallStopHandlers();
  const std::vector<std::string> common = CommonArguments(r, plan);

  LaunchTimes times;
  times.launched = std::chrono::steady_clock::now();
  times.launched_unix_s = process::UnixSeconds();
  ProcessGroup group;
  StartProcesses(r, plan, common, group);
  ExitCodes codes;
  const int grid_code = WaitForRun(plan, group, codes);
  StopProcesses(group, codes);
  times.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - times.launched).count();
  times.ended_unix_s = process::UnixSeconds();
  RemoveStaleSharedMemory(plan.domain);
  if (!plan.Here("grid_sim")) return HostEnded(*plan.host, codes);

  const bool equivalent = Summarise(r, plan, codes, times);
  if (comm::StopRequested()) return 130;
  if (grid_code != 0) return grid_code < 0 ? 4 : grid_code;
  return plan.scenario.launch.strict() && !equivalent ? kNotEquivalent : 0;
}

void AddShmCleanCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "shm-clean", "remove the shared memory that dead DDS processes of a domain left in /dev/shm");
  static int domain = 0;
  cmd->add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  cmd->callback([] { fmt::print("removed {} stale files\n", RemoveStaleSharedMemory(domain)); });
}

void AddLaunchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("launch",
                                 "run a scenario as DDS processes (grid_sim, area and VSC agents)");
  static LaunchRequest request;
  static bool no_plot = false;
  cmd->add_option("scenario", request.scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", request.out, "run folder")->required();
  cmd->add_option("--domain", request.domain,
                  "DDS domain id (default: the scenario's launch.domain)")
      ->check(CLI::Range(0, 232));
  cmd->add_flag("--no-plot", no_plot, "skip frequency.png");
  cmd->add_option("--secure", request.secure,
                  "DDS Security: the folder of `wadc security init` for this scenario; every "
                  "process authenticates as its own identity there")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--host", request.host,
                  "start only this host's processes of the scenario's launch.hosts, with a "
                  "participant profile for it (its address, every host an initial peer)");
  cmd->callback([] {
    request.plot = !no_plot;
    const int code = RunLaunch(request);
    if (code != 0) throw process::ExitWith{code};
  });
}

}  // namespace wadc::cli
