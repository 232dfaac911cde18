// SIGINT and SIGTERM ask a process to stop: its loops see StopRequested(), end the run
// cleanly and delete their DDS entities (a killed participant leaves shared memory behind).
#pragma once

namespace wadc::comm {

void InstallStopHandlers();
bool StopRequested();

}  // namespace wadc::comm
