// The link emulation's classification of a received UDP datagram (comm/link_emulation.cpp,
// LinkEmulation::HoldFor): the first code that reads what arrives from the network, before
// Fast DDS does. One LinkEmulation lives across the inputs as in a receiving process (it
// remembers which writer is which link), with two matched PMU writers (fuzz/rtps_wire.hpp),
// 16 links of delays 0 to 0.10 s, every third one losing half its samples. Any datagram
// gets a hold of 0 (not a PMU sample, or a link without delay), a link's delay, or is
// dropped; it is counted on at most one link, and on one when it is held or dropped.
#include <cmath>

#include "comm/link_emulation.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/rtps_wire.hpp"

namespace {

using wadc::fuzz::Finding;

constexpr int kLinks = 16;
constexpr double kStepS = 0.01;

wadc::comm::LinkEmulation& Emulation() {
  static wadc::comm::LinkEmulation* emulation = [] {
    wadc::ChannelModel channel;
    for (int g = 0; g < kLinks; ++g) {
      channel.delay_steps.push_back(g % 11);
      channel.loss_probability.push_back(g % 3 == 0 ? 0.5 : 0.0);
    }
    channel.seed = 7;
    auto* e = new wadc::comm::LinkEmulation(channel, kStepS);
    wadc::fuzz::rtps::MatchWriter(e, wadc::fuzz::rtps::kFirstWriter);
    wadc::fuzz::rtps::MatchWriter(e, wadc::fuzz::rtps::kSecondWriter);
    return e;
  }();
  return *emulation;
}

long Counted(const wadc::comm::LinkEmulation& e) {
  long n = 0;
  for (const auto& c : e.counts()) n += c.delayed + c.dropped;
  return n;
}

bool IsLinkDelay(const wadc::comm::LinkEmulation& e, double hold) {
  for (int g = 0; g < kLinks; ++g) {
    if (hold == e.delay_s(g)) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  wadc::comm::LinkEmulation& e = Emulation();
  const long before = Counted(e);
  const std::optional<double> hold = e.HoldFor(data, static_cast<std::uint32_t>(size));
  const long counted = Counted(e) - before;
  if (hold && !(std::isfinite(*hold) && (*hold == 0.0 || IsLinkDelay(e, *hold)))) {
    Finding("a hold that is neither 0 nor a link's delay: " + std::to_string(*hold));
  }
  if (counted > 1 || counted < 0) Finding("one datagram counted on several links");
  if ((!hold || *hold > 0.0) && counted != 1)
    Finding("a held or dropped datagram counted on no link");
  return 0;
}
