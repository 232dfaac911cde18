// The PMU gateway process (docs/c37118.md): subscribes to every area's PMU frames of a run
// (wadc/wams/pmu/area-<k>) and serves them as IEEE C37.118.2 streams over TCP, one PMU
// station per SG, until grid_sim's clock says the run finished or a stop is requested.
#pragma once

#include <memory>
#include <string>

#include "core/simulation/scenario.hpp"

namespace wadc::gateway {

class Gateway {
 public:
  // Its servers listen before its participant is made, so that a client may connect at
  // once; throws std::runtime_error naming an address or port it cannot listen on.
  explicit Gateway(const Scenario& s);
  ~Gateway();

  // Serves commands and data until the run finishes (its last steps sent) or a stop.
  void Serve();
  // Writes <run_dir>/pmu_gateway.json: what it served and what it refused.
  void Finish(const std::string& run_dir);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// pmu_gateway --connect HOST:PORT: the other way. Reads the C37.118.2 stream there
// (configuration first, then data) and publishes each data frame as the PMU frames of the
// case's areas (one frame per area and step, the step from the time stamp), until the
// stream ends or a stop; then writes <run_dir>/pmu_gateway.json. Throws std::runtime_error
// when it cannot connect, and c37118::FrameError when the stream's stations are no SGs of
// the case.
struct Upstream {
  std::string host;
  int port = 0;
  std::uint16_t idcode = 1;
};
void PublishStream(const Scenario& s, const Upstream& upstream, const std::string& run_dir);

}  // namespace wadc::gateway
