// The PMUs of some SGs, sending their states over the WAMS as frames (idl/wadc.idl,
// PmuFrame) on their area's topic. Where the links' delays are in the channel model, one
// frame per area and step carries all of the area's SGs (one writer per area, the links'
// default profile "wams/pmu"): what the links do to each SG is the receiver's model. Where
// the transport emulates each SG's link, each SG sends its own frame (its own writer, with
// its link's profile "wams/pmu[/<id>]"), since a datagram is what the transport delays.
#pragma once

#include <memory>
#include <vector>

#include "comm/endpoints.hpp"
#include "core/simulation/scenario.hpp"

namespace wadc::agent {

class PmuPublishers {
 public:
  enum class Frames { kPerArea, kPerGenerator };

  PmuPublishers(comm::Participant& participant, const Scenario& s,
                const std::vector<int>& generators, Frames frames);

  // The frames of measurement `m`; an SG with a non-finite state is flagged invalid.
  void Publish(const msg::PlantMeasurement& m);

  // Every writer has matched every actuator process that takes its area's frames.
  bool Matched() const;

 private:
  struct Stream {
    std::unique_ptr<comm::PmuWriter> writer;
    msg::PmuFrame frame;  // its fields that do not change from step to step, filled once
    int readers = 0;      // the actuator processes that take this area's frames
  };

  std::vector<Stream> streams_;
};

}  // namespace wadc::agent
