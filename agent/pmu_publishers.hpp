// The PMUs of some SGs: each samples its SG's states from the plant's measurement and sends
// them over its own WAMS link (its own writer, with its link's profile "wams/pmu[/<id>]").
#pragma once

#include <memory>
#include <vector>

#include "comm/endpoints.hpp"
#include "core/io/scenario.hpp"

namespace wadc::agent {

class PmuPublishers {
 public:
  PmuPublishers(comm::Participant& participant, const Scenario& s, const std::vector<int>& generators);

  // One sample per SG of measurement `m`, flagged invalid when a state is not finite.
  void Publish(const msg::PlantMeasurement& m);

  // Every one of `readers` actuator processes has matched every link.
  bool Matched(int readers) const;

 private:
  const Scenario& s_;
  std::vector<int> generators_;
  std::vector<std::unique_ptr<comm::PmuWriter>> writers_;
};

// Seconds of the system clock, the one every process on a host shares: a sample's send time,
// against which its receiver measures the transport latency.
double WallSeconds();

}  // namespace wadc::agent
