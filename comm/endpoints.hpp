// The typed endpoints of the project's topics (docs/architecture.md), one writer and one
// reader type per wire type of idl/wadc.idl, each decoding as comm::WireTypes does
// (wire_types.hpp: a sample that does not decode is dropped, never thrown). Included by the
// processes with participant.hpp.
#pragma once

#include <string>
#include <vector>

#include "comm/participant.hpp"
#include "comm/wire_types.hpp"

namespace wadc::comm {

using MeasurementWriter = Writer<msg::PlantMeasurement, Decoding<msg::PlantMeasurementPubSubType>>;
using MeasurementReader = Reader<msg::PlantMeasurement, Decoding<msg::PlantMeasurementPubSubType>>;
using PmuWriter = Writer<msg::PmuFrame, Decoding<msg::PmuFramePubSubType>>;
using PmuReader = Reader<msg::PmuFrame, Decoding<msg::PmuFramePubSubType>>;
using CommandWriter = Writer<msg::CommandFrame, Decoding<msg::CommandFramePubSubType>>;
using CommandReader = Reader<msg::CommandFrame, Decoding<msg::CommandFramePubSubType>>;
using PolicyWriter = Writer<msg::Policy, Decoding<msg::PolicyPubSubType>>;
using PolicyReader = Reader<msg::Policy, Decoding<msg::PolicyPubSubType>>;
using ClockWriter = Writer<msg::SimClock, Decoding<msg::SimClockPubSubType>>;
using ClockReader = Reader<msg::SimClock, Decoding<msg::SimClockPubSubType>>;
using StatusWriter = Writer<msg::AgentStatus, Decoding<msg::AgentStatusPubSubType>>;
using StatusReader = Reader<msg::AgentStatus, Decoding<msg::AgentStatusPubSubType>>;
using ReportWriter = Writer<msg::AgentReport, Decoding<msg::AgentReportPubSubType>>;
using ReportReader = Reader<msg::AgentReport, Decoding<msg::AgentReportPubSubType>>;
using SetupWriter = Writer<msg::TrainingSetup, Decoding<msg::TrainingSetupPubSubType>>;
using SetupReader = Reader<msg::TrainingSetup, Decoding<msg::TrainingSetupPubSubType>>;
using RequestWriter = Writer<msg::RolloutRequest, Decoding<msg::RolloutRequestPubSubType>>;
using RequestReader = Reader<msg::RolloutRequest, Decoding<msg::RolloutRequestPubSubType>>;
using ResultWriter = Writer<msg::RolloutResult, Decoding<msg::RolloutResultPubSubType>>;
using ResultReader = Reader<msg::RolloutResult, Decoding<msg::RolloutResultPubSubType>>;
using CaseWriter = Writer<msg::SweepCase, Decoding<msg::SweepCasePubSubType>>;
using CaseReader = Reader<msg::SweepCase, Decoding<msg::SweepCasePubSubType>>;
using RunRequestWriter =
    Writer<msg::ScenarioRunRequest, Decoding<msg::ScenarioRunRequestPubSubType>>;
using RunRequestReader =
    Reader<msg::ScenarioRunRequest, Decoding<msg::ScenarioRunRequestPubSubType>>;
using RunResultWriter = Writer<msg::ScenarioRunResult, Decoding<msg::ScenarioRunResultPubSubType>>;
using RunResultReader = Reader<msg::ScenarioRunResult, Decoding<msg::ScenarioRunResultPubSubType>>;

// The topics of a worker service: what its workers read once, the requests, the results.
struct ServiceTopics {
  const char* setup;
  const char* request;
  const char* result;
};

template <class T>
inline constexpr bool kIsReader = false;
template <class M, class P>
inline constexpr bool kIsReader<Reader<M, P>> = true;

// The endpoints of a worker service and of the status topic, from either side: the client
// writes the setup and the requests and reads the results, a worker the reverse (the
// trainer's rollouts, a sweep's runs). What a side reads wakes its waiter.
template <class Setup, class Requests, class Results, class Status>
struct ServiceEndpoints {
  ServiceEndpoints(const std::string& name, int domain_id,
                   const std::vector<std::string>& profile_files, const SecureIdentity& security,
                   const ServiceTopics& topics)
      : participant(name, domain_id, profile_files, nullptr, security),
        setup(participant, topics.setup, topics.setup),
        requests(participant, topics.request, topics.request),
        results(participant, topics.result, topics.result),
        status(participant, topic::kStatus, topic::kStatus) {
    AttachReaders(setup, requests, results, status);
  }
  Participant participant;
  Setup setup;
  Requests requests;
  Results results;
  Status status;
  DataWaiter waiter;

 private:
  template <class... Endpoint>
  void AttachReaders(const Endpoint&... endpoints) {
    (AttachIfReader(endpoints), ...);
  }
  template <class Endpoint>
  void AttachIfReader(const Endpoint& endpoint) {
    if constexpr (kIsReader<Endpoint>) waiter.Attach(endpoint);
  }
};

}  // namespace wadc::comm
