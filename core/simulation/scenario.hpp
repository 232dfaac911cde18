// The scenario file: which case, which plant, how long, which disturbances, which gain.
// Paths inside a scenario are relative to the scenario file. Documented in
// docs/scenario-format.md; later tools (training, launch) extend the same format.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "core/analysis/power_flow.hpp"
#include "core/control/delay_compensator.hpp"
#include "core/control/wams_channel.hpp"
#include "core/control_step.hpp"
#include "core/io/case.hpp"
#include "core/io/yaml_node.hpp"
#include "core/models/disturbance.hpp"
#include "core/models/machine_model.hpp"

namespace wadc {

// How `wadc launch` runs the scenario as DDS processes (docs/architecture.md, "Two time modes").
// One host of a run across machines: its name, the IPv4 address its processes bind to and
// are found at, and the run's processes it runs ("grid_sim", "area-3", "vsc-V1").
struct LaunchHost {
  std::string name;
  std::string address;
  std::vector<std::string> processes;
};

struct LaunchOptions {
  enum class TimeMode { kLockstep, kRealtime };
  enum class FailSafe { kHoldLast, kZero };  // a control input whose command did not come
  // Lockstep: strict never advances without every command (a dead agent holds the clock until
  // its restart, or the run fails after restart_timeout_s); deadline gives a step's missing
  // commands the fail-safe after command_deadline_s (soak and realtime-like studies).
  enum class Lockstep { kStrict, kDeadline };
  TimeMode mode = TimeMode::kLockstep;
  Lockstep lockstep = Lockstep::kStrict;
  FailSafe fail_safe = FailSafe::kHoldLast;
  double command_deadline_s = 1.0;  // wall clock, lockstep: how long grid_sim waits a step
  double startup_timeout_s = 30.0;  // wall clock: every process matched and ready
  double restart_timeout_s = 60.0;  // wall clock, strict lockstep: how long a step waits
  int domain_id = 0;
  std::string participant_file;  // the participant profile (transports, discovery)
  std::string topics_file;       // the topics' profiles
  std::string security_dir;      // DDS Security (a process's --secure); empty: none
  int area_agents = 0;           // what the case needs: one per area ...
  int vsc_agents = 0;            // ... and one per VSC
  // grid_sim's and the agents' threads under SCHED_FIFO at this priority (1-99), so that a
  // sample's receiver runs when it arrives whatever else the machine does; 0: the default
  // scheduler.
  int fifo_priority = 0;
  // Where each process runs when `wadc launch --host NAME` starts one host's share; empty:
  // one host. Which processes a case has is checked where the roles are known
  // (process/roles.hpp, RequireHostsCoverRun).
  std::vector<LaunchHost> hosts;
  // `wadc launch` records the run's topics into <run folder>/record.db3 (`wadc record`,
  // docs/record-replay.md).
  bool record = false;

  // A lockstep run that never advances without every command.
  bool strict() const { return mode == TimeMode::kLockstep && lockstep == Lockstep::kStrict; }
};

// What `wadc launch` trains before the run (docs/architecture.md: the trainer collects rollouts
// from the running system): the statistics of xi' from lockstep rollouts of the linear plant over
// DDS through this scenario's links, SGDmax with rollout workers over DDS, then the run
// itself with the trained gain.
struct LaunchTraining {
  std::string scenario_file;  // the training scenario (design, weights, c, Lambda, SGDmax)
  int statistics_runs = 4;    // DDS rollouts for the statistics of xi'
  long iterations = 0;        // SGDmax iterations; 0: the training scenario's
  int workers = 2;            // `trainer worker` processes
};

// c37118: the PMU gateway's IEEE C37.118.2 streams (pmu_gateway/, docs/c37118.md), one
// TCP server per stream, all carrying one PMU station per SG.
struct C37118Stream {
  int port = 4712;
  bool integer = false;  // 16-bit integer phasors, FREQ/DFREQ and analogs; else float
  int idcode = 1;        // the stream's IDCODE (the stations' are 1000 + SG index)
};
struct C37118Options {
  std::string address = "127.0.0.1";  // where the servers listen
  double voltage_base_kv = 345.0;     // line-to-line: the phasors' 1 pu
  std::vector<C37118Stream> streams;
};

struct Scenario {
  std::string file;
  std::string case_file;
  ModelOrder model = ModelOrder::kSixth;
  bool linear_plant = false;  // the 4th-order model linearized (the design model) instead
  ExciterChoice exciters = ExciterChoice::kPaper;
  double horizon_s = 20.0;
  double step_s = kControlStepS;
  std::uint64_t seed = 1;
  std::string gain_file;  // empty: no WADC (K = 0)
  Eigen::MatrixXd gain;   // K, checked at load (0 rows without a gain)
  // The WAMS channel between the PMUs and the control nodes: delays and losses (paper
  // III, V-D), as specified; ScenarioLinks draws them. Absent: every node sees every state
  // at once. With channel: {qos: FILE} the links are a Fast DDS profile file, read by comm/
  // (core has no DDS); until then `channel.links` is empty and the draw refuses.
  bool has_channel = false;
  ChannelSpec channel;
  // delay_compensator: the DC baseline of Section V (core/control/delay_compensator.hpp)
  // instead of the plain structured feedback.
  bool has_delay_compensator = false;
  DelayCompensatorSpec delay_compensator;
  LaunchOptions launch;
  bool has_train = false;
  LaunchTraining train;
  bool has_c37118 = false;
  C37118Options c37118;
  std::vector<double> vsc_power_percent;  // operating-point change of each VSC's p0
  std::vector<Branch> branches_out;       // operating-point outages, gone from `grid`
  Case grid;                              // the case with the operating point applied
  PowerFlowResult power_flow;
  DisturbanceSchedule disturbances;
  // Cyber perturbations of the WAMS and the receivers' checks (core/control/wams_attack.hpp).
  std::vector<WamsAttack> attacks;
  SampleChecks sample_checks;
};

// Loads and validates the scenario, its case and its disturbances, and solves the power flow.
Scenario LoadScenario(const std::string& path);

// The scenario's links drawn from its channel's specification (DrawChannel); ideal ones
// without a channel.
ChannelModel ScenarioLinks(const Scenario& s);

// The channel the control nodes receive through: `links` (the scenario's, or ideal ones
// where the transport makes the delays) with the scenario's attacks and sample checks.
ChannelModel ReceivingChannel(const Scenario& s, ChannelModel links);

}  // namespace wadc
