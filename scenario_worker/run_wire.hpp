// What a sweep and its scenario workers put on the wadc/experiment/* topics and take off them:
// a run's request from the sweep's run (texts, gain, design settings), the design and the
// scenario a worker rebuilds from it, and the measures both ways, field by field (doubles go
// over CDR bit for bit).
#pragma once

#include <chrono>
#include <string>

#include "comm/endpoints.hpp"
#include "core/experiments/sweep.hpp"
#include "core/stopwatch.hpp"

namespace wadc::scenario_worker {

using Clock = SteadyClock;
// How long a loop waits for data before it looks at its timeouts and the stop signal.
inline constexpr auto kPoll = std::chrono::milliseconds(100);

// The endpoints of either side on kScenarioTopics. The sweep also reads the statuses: its
// workers' ready, done and failed. A worker reads none: with a status reader of its own, its
// status writer would match that reader, and a last status would count as delivered before
// the sweep had it.
using SweepEndpoints = comm::ServiceEndpoints<comm::CaseWriter, comm::RunRequestWriter,
                                              comm::RunResultReader, comm::StatusReader>;
using WorkerEndpoints = comm::ServiceEndpoints<comm::CaseReader, comm::RunRequestReader,
                                               comm::RunResultWriter, comm::StatusWriter>;
// The wadc/experiment/* topics: the cases (the setup), the runs' requests and results.
inline constexpr comm::ServiceTopics kScenarioTopics{
    comm::topic::kRunCase, comm::topic::kRunRequest, comm::topic::kRunResult};

// The whole text of a file; throws InputError naming it.
std::string ReadText(const std::string& path);

// The case file a scenario file names, as a path from here (the scenario names it from its
// own folder).
std::string CaseFileOf(const std::string& scenario_file);

// The scenario's text with its case at `case_file` instead: what a worker runs.
std::string WithCase(const std::string& scenario_yaml, const std::string& case_file);

// The request of `run` with its scenario's text and its case's number (the case's text goes
// once, as a SweepCase), addressed to no one yet.
msg::ScenarioRunRequest RequestOf(const SweepRun& run, const std::string& scenario_yaml,
                                  std::uint32_t case_id, double r, int watched_generator);
// The design the request names, as the sweep holds it.
DesignUnderTest DesignOf(const msg::ScenarioRunRequest& r);

msg::ScenarioRunResult ResultOf(const msg::ScenarioRunRequest& r, const std::string& worker,
                                const RunMeasures& m);
// A request the worker could not run: why, and whether the input was at fault.
msg::ScenarioRunResult FailureOf(const msg::ScenarioRunRequest& r, const std::string& worker,
                                 const std::string& error, bool input_error);
RunMeasures MeasuresOf(const msg::ScenarioRunResult& r);

}  // namespace wadc::scenario_worker
