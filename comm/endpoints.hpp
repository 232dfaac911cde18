// The typed endpoints of the project's topics (docs/architecture.md), one writer and one reader type per wire type
// of idl/wadc.idl. Included by the processes with participant.hpp.
#pragma once

#include "comm/participant.hpp"
#include "idl/wadcPubSubTypes.h"

namespace wadc::comm {

using MeasurementWriter = Writer<msg::PlantMeasurement, msg::PlantMeasurementPubSubType>;
using MeasurementReader = Reader<msg::PlantMeasurement, msg::PlantMeasurementPubSubType>;
using PmuWriter = Writer<msg::PmuFrame, msg::PmuFramePubSubType>;
using PmuReader = Reader<msg::PmuFrame, msg::PmuFramePubSubType>;
using CommandWriter = Writer<msg::CommandFrame, msg::CommandFramePubSubType>;
using CommandReader = Reader<msg::CommandFrame, msg::CommandFramePubSubType>;
using PolicyWriter = Writer<msg::Policy, msg::PolicyPubSubType>;
using PolicyReader = Reader<msg::Policy, msg::PolicyPubSubType>;
using ClockWriter = Writer<msg::SimClock, msg::SimClockPubSubType>;
using ClockReader = Reader<msg::SimClock, msg::SimClockPubSubType>;
using StatusWriter = Writer<msg::AgentStatus, msg::AgentStatusPubSubType>;
using StatusReader = Reader<msg::AgentStatus, msg::AgentStatusPubSubType>;
using SetupWriter = Writer<msg::TrainingSetup, msg::TrainingSetupPubSubType>;
using SetupReader = Reader<msg::TrainingSetup, msg::TrainingSetupPubSubType>;
using RequestWriter = Writer<msg::RolloutRequest, msg::RolloutRequestPubSubType>;
using RequestReader = Reader<msg::RolloutRequest, msg::RolloutRequestPubSubType>;
using ResultWriter = Writer<msg::RolloutResult, msg::RolloutResultPubSubType>;
using ResultReader = Reader<msg::RolloutResult, msg::RolloutResultPubSubType>;
using RunRequestWriter = Writer<msg::ScenarioRunRequest, msg::ScenarioRunRequestPubSubType>;
using RunRequestReader = Reader<msg::ScenarioRunRequest, msg::ScenarioRunRequestPubSubType>;
using RunResultWriter = Writer<msg::ScenarioRunResult, msg::ScenarioRunResultPubSubType>;
using RunResultReader = Reader<msg::ScenarioRunResult, msg::ScenarioRunResultPubSubType>;

}  // namespace wadc::comm
