// SIGINT and SIGTERM ask a process to stop: its loops see StopRequested(), end the run
// cleanly and delete their DDS entities (a killed participant leaves shared memory behind).
// Every DataWaiter also waits on StopCondition(), so that a loop blocked on DDS wakes at
// the signal instead of at its next timeout.
#pragma once

namespace eprosima::fastdds::dds {
class GuardCondition;
}  // namespace eprosima::fastdds::dds

namespace wadc::comm {

void InstallStopHandlers();
bool StopRequested();
// Triggered once a stop is requested.
eprosima::fastdds::dds::GuardCondition& StopCondition();

}  // namespace wadc::comm
