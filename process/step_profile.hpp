// Where a process's wall time goes during a run's steps (the "time-waiting profile"): the
// loop switches between named phases (waiting for its inputs, taking them off the wire,
// computing, writing) and the profile sums each phase's time; beside it, when each of the
// process's inputs arrived within its step (grid_sim: each agent's commands after the
// measurement went out; an agent: each area's PMU frames after the step opened). Goes into
// each process's report and, summed, into the launch summary. No DDS.
#pragma once

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace wadc::process {

class StepProfile {
 public:
  using Clock = std::chrono::steady_clock;

  // `phases`: the names of the loop's phases; the profile starts in the first.
  explicit StepProfile(std::vector<std::string> phases);

  // From now on, the time is phase `phase`'s (an index into the names).
  void Switch(int phase);
  // The loop's step `step` began now (the steps are counted, the arrivals timed from here).
  void BeginStep(long step);
  // Input `source` of step `step` arrived now; before its step began (a frame that came
  // ahead of the measurement) it counts as 0.
  void Arrived(const std::string& source, long step);

  // {"steps", "ms_per_step": {phase: mean}, "arrival_ms": {source: {p50, p99, max}},
  //  "cpu_ms_per_step", "context_switches_per_step": {voluntary, involuntary}}; the phases'
  // times are those since the first step began; the CPU time (user and system, every thread
  // of the process, Fast DDS's too) and the context switches are those from the first
  // step's beginning to the last one's.
  nlohmann::json Json() const;

 private:
  struct Usage {
    double cpu_s = 0.0;
    long voluntary_switches = 0;
    long involuntary_switches = 0;
  };
  static Usage ProcessUsage();

  std::vector<std::string> names_;
  std::vector<Clock::duration> spent_;
  int phase_ = 0;
  Clock::time_point since_;
  long steps_ = 0;
  long step_ = -1;
  Clock::time_point step_began_;
  std::map<std::string, std::vector<double>> arrival_ms_;
  Usage first_step_usage_;
  Usage last_step_usage_;
};

// Seconds of the system clock, the one every process on a host shares: a PMU frame's send
// time, against which its receiver measures the transport latency, and the moments of a
// run's start-up and stop in the processes' reports, which the launch lines up.
double UnixSeconds();

// Where `profile` (a StepProfile's Json) says the step goes, as one line of the launch
// summary: "plant 0.14, waiting 0.41 (last: area-2 p50 0.38), writing 0.02 ms a step".
std::string ProfileLine(const nlohmann::json& profile);

}  // namespace wadc::process
