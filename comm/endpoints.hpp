// The typed endpoints of the project's topics (docs/architecture.md), one writer and one
// reader type per wire type of idl/wadc.idl, each decoding as comm::WireTypes does
// (wire_types.hpp: a sample that does not decode is dropped, never thrown). Included by the
// processes with participant.hpp.
#pragma once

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
using RunRequestWriter =
    Writer<msg::ScenarioRunRequest, Decoding<msg::ScenarioRunRequestPubSubType>>;
using RunRequestReader =
    Reader<msg::ScenarioRunRequest, Decoding<msg::ScenarioRunRequestPubSubType>>;
using RunResultWriter = Writer<msg::ScenarioRunResult, Decoding<msg::ScenarioRunResultPubSubType>>;
using RunResultReader = Reader<msg::ScenarioRunResult, Decoding<msg::ScenarioRunResultPubSubType>>;

}  // namespace wadc::comm
