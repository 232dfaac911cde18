// The communication channel of the WAMS (paper sections III and V-D): SG i's PMU state
// reaches every remote control node after a time-invariant delay of h_i steps; each packet
// is lost with probability p_i, independently per link and step, and the receiver then
// holds the last state it received. A control node sees its own SG's state undelayed and
// lossless. One model for every transport: the in-process simulator and the DDS runtime
// both use NodeChannel and ControlInput.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/control/structured_gain.hpp"
#include "core/control/wams_attack.hpp"

namespace wadc {

// The longest delay a link may be given (s): every parser of delays checks against it.
inline constexpr double kMaxLinkDelayS = 10.0;

// What a scenario or a link's QoS profile says about SG i's link: h_i ~ U[min, max] (a fixed
// delay when min == max) and the loss probability.
struct LinkSpec {
  double min_delay_s = 0.0;
  double max_delay_s = 0.0;
  double loss_probability = 0.0;
};

// A channel as a scenario specifies it, before any draw: the links' distributions, the seed
// of the draws and the losses, and the loss model. Links given by a Fast DDS profile file
// (`channel: {qos: FILE}`) are read by comm/ (core has no DDS), which fills `links`.
struct ChannelSpec {
  std::vector<LinkSpec> links;  // per SG, the case's order; empty until a qos file is read
  std::uint64_t seed = 0;
  bool slot_losses = false;
  std::string qos_file;  // empty: the links are the scenario's own
};

struct ChannelModel {
  std::vector<int> delay_steps;          // h_i per SG
  std::vector<double> loss_probability;  // p_i per SG
  std::uint64_t seed = 0;                // of the delays and the losses
  // The paper's slot model (Section V-D): one draw per step for every link and node, the
  // whole measurement held; otherwise each link and node draws apart.
  bool slot_losses = false;
  // Cyber perturbations of the links and what a receiver checks of a sample (wams_attack.hpp).
  std::vector<WamsAttack> attacks;
  SampleChecks checks;

  int max_delay_steps() const;
};

// One draw per link from a single std::mt19937_64(seed), in SG order, rounded to whole
// steps; a fixed-delay link takes its draw too, so editing one link leaves the others'.
ChannelModel SampleChannel(const std::vector<LinkSpec>& links, double step_s, std::uint64_t seed);
// Every link alike: h_i ~ U[0, max_delay_s], loss p.
ChannelModel SampleChannel(int num_generators, double max_delay_s, double step_s,
                           double loss_probability, std::uint64_t seed);

// The channel of a specification: SampleChannel of its links and seed, with its loss model.
// Throws InputError when the links of a qos file were never read.
ChannelModel DrawChannel(const ChannelSpec& spec, double step_s);

// No delay, no loss on any link.
ChannelModel IdealChannel(int num_generators);

// Whether the packet of SG `generator` sent at step `t` is lost on its way to control node
// `node`: a pure function of (seed, node, generator, t) (of (seed, t) with slot losses), so
// that any process can reproduce the draws of any link without sharing a random-number
// stream.
bool PacketLost(const ChannelModel& channel, int node, int generator, long t);

// The WAMS as one control node receives it. PMU samples arrive in any order; at step t the
// node holds, per SG, the state of step t - h_i unless that packet was lost (then the last
// one it held). Before any packet arrived it holds zeros, the operating point.
class NodeChannel {
 public:
  NodeChannel(ControlNode node, int node_index, const ChannelModel& model, int num_generators);

  // A PMU sample of SG `generator` taken at step `sent` (4 states).
  void Receive(int generator, long sent, const Eigen::Ref<const Eigen::VectorXd>& state);
  // That a remote SG's sample sent at `sent` arrived past the checks' wait time by the
  // receiver's own clock (realtime): counted as stale and never held, but arrived, so that
  // no step waits for it (as for one the wait time refuses at its step).
  void ReceiveStale(int generator, long sent);
  // Whether everything step t needs from SG `generator` has arrived.
  bool HasArrived(int generator, long t) const;
  // Whether it never will: a newer sample came first (each link delivers in order).
  bool WasSkipped(int generator, long t) const {
    return newest_[generator] > SentFor(generator, t);
  }
  // Moves to step t. A sample that has not arrived by then, or has a non-finite state (a
  // PMU's invalid data), is dropped like a lost one: the node holds the last. Lockstep
  // callers first wait, with HasArrived, for the links their gain row uses.
  void Advance(long t);
  // Realtime with the delays in the transport (the model's are zero): whether SG i's link
  // brought a sample newer than the one held, and the move to step t that holds, per SG,
  // the newest valid sample received that was sent by step t.
  bool HasNewer(int generator) const { return newest_[generator] > held_step_[generator]; }
  void AdvanceToNewest(long t);
  // A node that joins a running system at step t0: samples sent before t0 never come, and
  // the node holds the operating point for those links until newer ones arrive.
  void StartAt(long t0) { start_step_ = t0; }
  // The step of the state held for SG i, -1 before any arrived.
  long HeldStep(int generator) const { return held_step_[generator]; }
  // Packets of SG i lost on their way here so far.
  long LostPackets(int generator) const { return lost_[generator]; }
  // The delay of SG i's states at this node, in steps (0 for its own SG).
  int DelaySteps(int generator) const;
  // What the attacks did to SG i's samples here, and what the checks refused.
  const LinkTampering& Tampering(int generator) const { return tampering_[generator]; }

  const Eigen::VectorXd& held() const { return held_; }
  const ControlNode& node() const { return node_; }

 private:
  long SentFor(int generator, long t) const { return t - DelaySteps(generator); }
  // The sample of SG i sent at `sent` as this node takes it for step t: attacked, then
  // checked. False when there is none to take (withheld by an attack, non-finite, refused):
  // hold the last.
  bool Take(int generator, long sent, long t, Eigen::Vector4d* sample);
  const WamsAttack* AttackOn(int generator, long sent) const;

  ControlNode node_;
  int node_index_;
  ChannelModel model_;
  int depth_;                    // ring slots per SG
  Eigen::MatrixXd ring_;         // 4 per SG x depth
  std::vector<long> ring_step_;  // the step of each slot, -1 when empty
  Eigen::VectorXd held_;
  std::vector<long> held_step_;
  std::vector<long> lost_;
  std::vector<long> newest_;  // per SG, the newest step received
  long start_step_ = 0;
  std::vector<LinkTampering> tampering_;
  std::vector<long> examined_;  // per SG, the newest sample AdvanceToNewest looked at
  // Per SG a replay or a moved time stamp draws on: the samples received, by step.
  std::vector<long> history_steps_;
  std::vector<std::map<long, Eigen::Vector4d>> history_;
};

// The control law of node l: u_l = -K_l x~(l), K_l its row of the gain.
double ControlInput(const Eigen::Ref<const Eigen::RowVectorXd>& gain_row,
                    const NodeChannel& channel);

// Every control node of a design fed with the same PMU states, in one process.
class WamsChannel {
 public:
  WamsChannel(const std::vector<ControlNode>& nodes, ChannelModel model, int num_generators);

  // Publishes the PMU states x_t (4 per SG) of the next step and delivers what arrives.
  void Publish(const Eigen::VectorXd& x);
  // x~(l): the states control node l holds now, 4 per SG.
  const Eigen::VectorXd& Received(int node) const { return nodes_[node].held(); }
  const NodeChannel& node(int l) const { return nodes_[l]; }
  long step() const { return t_; }
  const ChannelModel& model() const { return model_; }

 private:
  ChannelModel model_;
  int num_generators_;
  std::vector<NodeChannel> nodes_;
  long t_ = -1;
};

// u = -K x~: each control node's row of K applied to the states it holds.
Eigen::VectorXd StructuredControl(const Eigen::MatrixXd& k, const WamsChannel& channel);

}  // namespace wadc
