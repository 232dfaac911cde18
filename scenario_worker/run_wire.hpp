// What a sweep and its scenario workers put on the wadc/experiment/* topics and take off them:
// a run's request from the sweep's run (texts, gain, design settings), the design and the
// scenario a worker rebuilds from it, and the measures both ways, field by field (doubles go
// over CDR bit for bit).
#pragma once

#include <chrono>
#include <string>

#include "comm/endpoints.hpp"
#include "core/experiments/sweep.hpp"

namespace wadc::scenario_worker {

using Clock = std::chrono::steady_clock;
// How long a loop waits for data before it looks at its timeouts and the stop signal.
inline constexpr auto kPoll = std::chrono::milliseconds(100);

double SecondsSince(Clock::time_point t0);

// The whole text of a file; throws InputError naming it.
std::string ReadText(const std::string& path);

// The case file a scenario file names, as a path from here (the scenario names it from its
// own folder).
std::string CaseFileOf(const std::string& scenario_file);

// The scenario's text with its case at `case_file` instead: what a worker runs.
std::string WithCase(const std::string& scenario_yaml, const std::string& case_file);

// The request of `run` with the texts of its scenario and case, addressed to no one yet.
msg::ScenarioRunRequest RequestOf(const SweepRun& run, const std::string& scenario_yaml,
                                  const std::string& case_yaml, double r, int watched_generator);
// The design the request names, as the sweep holds it.
DesignUnderTest DesignOf(const msg::ScenarioRunRequest& r);

msg::ScenarioRunResult ResultOf(const msg::ScenarioRunRequest& r, const std::string& worker,
                                const RunMeasures& m);
// A request the worker could not run: why, and whether the input was at fault.
msg::ScenarioRunResult FailureOf(const msg::ScenarioRunRequest& r, const std::string& worker,
                                 const std::string& error, bool input_error);
RunMeasures MeasuresOf(const msg::ScenarioRunResult& r);

}  // namespace wadc::scenario_worker
