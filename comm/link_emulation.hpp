// WAMS link delay and loss in the transport path, for realtime runs across hosts where the
// kernel has no netem: a Fast DDS ChainingTransport over the participant's UDP transports
// that holds each datagram carrying a PMU sample for its link's delay, or drops it with the
// link's loss probability, before Fast DDS sees it. A participant profile turns it on with
// the property wadc.transport.link_emulation = receive; the links are the run's channel
// (the same seeded draws per SG as the lockstep channel: h_i in whole control steps).
// Which datagrams are PMU samples: those whose DATA submessage comes from a writer the
// process's PMU reader has matched (it listens to the reader's matches: Fast DDS 2.9 does
// not implement get_matched_publications); the SG is the frame's stream key.
// Everything else passes with no delay, through the same delivery thread (Fast DDS's
// receivers expect one thread per input channel).
#pragma once

#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastrtps/rtps/common/Guid.h>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "core/control/wams_channel.hpp"
#include "core/simulation/scenario.hpp"

namespace wadc::comm {

inline constexpr const char* kLinkEmulationProperty = "wadc.transport.link_emulation";

class LinkEmulation final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  struct LinkCount {
    long delayed = 0;  // datagrams held for the link's delay and delivered
    long dropped = 0;  // datagrams lost
  };

  // Delays of `channel` in seconds (its delay steps times step_s) and its loss probability.
  LinkEmulation(const ChannelModel& channel, double step_s);

  // The PMU reader's matched writers: whose DATA are PMU samples.
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;

  // How long to hold a received datagram (0 when it carries no PMU sample), or none to drop.
  std::optional<double> HoldFor(const std::uint8_t* datagram, std::uint32_t size);

  double delay_s(int generator) const { return delay_s_[generator]; }
  double loss(int generator) const { return loss_[generator]; }
  std::vector<LinkCount> counts() const;

 private:
  // The generator of the first PMU sample in an RTPS message, or -1.
  int PmuGenerator(const std::uint8_t* m, std::uint32_t size);

  std::vector<double> delay_s_;
  std::vector<double> loss_;
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> pmu_writers_;
  std::map<eprosima::fastrtps::rtps::GUID_t, int> writer_links_;  // seen in a DATA: its SG
  std::vector<LinkCount> counts_;
  std::mt19937_64 rng_;
};

// The scenario's links for the transport when its participant profile asks for them, else
// null. Throws InputError for a lockstep run: lockstep delays in simulation time.
std::shared_ptr<LinkEmulation> TransportLinks(const Scenario& s);

// `low` (a UDP transport of the participant) with the links emulated on receive.
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> WithLinkEmulation(
    std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low,
    std::shared_ptr<LinkEmulation> emulation);

}  // namespace wadc::comm
