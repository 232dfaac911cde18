// What an agent writes into <run_dir>/<name>.json at the end of a run: per actuator and link
// the delay applied, the packets lost, the sample ages; per link received the wall-clock
// transport times.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "agent/actuator.hpp"
#include "comm/link_emulation.hpp"
#include "core/io/case.hpp"

namespace wadc::agent {

// `transport`: the links emulated there, whose delays the channel model does not hold (null
// when the model holds them).
nlohmann::json ActuatorReport(const Actuator& a, const Case& c, double step_s,
                              const comm::LinkEmulation* transport);

// Per SG link: the wall-clock time from the PMU's send to this process's take (the
// transport's emulated delay included), of the first samples only: a bounded report.
class LatencyLog {
 public:
  explicit LatencyLog(int num_generators) : ms_(num_generators) {}
  void Add(int generator, double ms);
  // Per link received: samples, min, p50, p99, and what the transport's emulation did.
  nlohmann::json PerLink(const Case& c, const comm::LinkEmulation* transport) const;
  // Over every link: p50, p99, p99.9, samples.
  nlohmann::json Overall() const;

 private:
  std::vector<std::vector<double>> ms_;
};

}  // namespace wadc::agent
