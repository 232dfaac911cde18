// One control node's actuator: what it commands and when. Samples in, commands out; no DDS
// (the agent's loop takes the samples off the wire and writes the commands back), so that
// tests/actuator_test.cpp drives it step by step.
//   lockstep: step t is commanded once every link its gain row uses has brought what the
//     channel model says step t holds (the sample of t - h_i), or never will (a newer one
//     came first: skipped), or is down (its PMU is silent: LinkHealth); the held state is
//     then the last one, as for a lost packet. An invalid sample (its quality flag, or a
//     non-finite state) is held like a lost one.
//   realtime (CommandFreshest): the clock's newest step, once its samples are in or half a
//     step has passed (`force`); steps it fell behind on are skipped.
//   delays in the transport (Delays::kInTransport): the model's delays are zero and each
//     link's newest sample is the one to use.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

#include "core/control/structured_gain.hpp"
#include "core/control/wams_channel.hpp"
#include "core/models/machine_model.hpp"

namespace wadc::agent {

inline constexpr int kStates = kWadcStatesPerGenerator;

// The input of one control node for one step: u_l = -K_l x~(l).
struct Command {
  long step = 0;
  double value = 0.0;
  double oldest_sample_age_s = 0.0;  // of the states it used, simulation time
};

// What one link did at one actuator, for the run's summary.
struct LinkRecord {
  long used = 0;  // steps the actuator used this link's state
  long down = 0;  // of those, steps it went on without this step's sample: the link
                  // was down, the sample was skipped, or (realtime) half a step passed
  long aged = 0;  // of those, steps with a received state (the ages below)
  double age_sum_s = 0.0;
  double age_min_s = std::numeric_limits<double>::infinity();
  double age_max_s = 0.0;
};

class Actuator {
 public:
  // Where the links' delays are: in the channel model (held at the receiver, in simulation
  // time) or in the transport (the model's are zero; command from each link's newest sample).
  enum class Delays { kInModel, kInTransport };

  // `index`: the node's index in u's order (SGs, then VSCs).
  Actuator(ControlNode node, int index, const ChannelModel& model, int num_generators,
           Delays delays);

  // A PMU sample of SG `generator` taken at step `sent`; `valid` false (the PMU's quality
  // flag) drops it at its step like a lost one.
  void Receive(int generator, long sent, const Eigen::Vector4d& state, bool valid);
  // One that came past the sample checks' wait time by this process's clock (realtime):
  // refused, but the node's own SG's, measured here and never over the WAMS, is taken.
  void ReceiveLate(int generator, long sent, const Eigen::Vector4d& state, bool valid);
  // Its own SG's states straight from the plant's measurement (4 per SG), with no link
  // between: the model's own state is undelayed, and a transport that delays every datagram
  // of a link cannot spare one receiver in the process.
  void ReceiveOwn(long step, const Eigen::Ref<const Eigen::VectorXd>& wadc_state);

  // Its row of K (4 per SG); throws InputError naming the node on a wrong size or a
  // non-finite gain.
  void SetGainRow(const std::vector<double>& row, unsigned version);
  bool has_policy() const { return version_ > 0; }
  unsigned version() const { return version_; }
  int index() const { return index_; }

  // Joining a run already at step t0 (a restarted agent).
  void StartAt(long t0);

  // Lockstep: the commands of every step up to `clock_step` whose samples are complete
  // (`link_down[i]`: SG i's link is not waited for).
  std::vector<Command> CommandUpTo(long clock_step, double step_s,
                                   const std::vector<bool>& link_down);
  // Realtime: the command of step t from the freshest states held, once its samples are in
  // or `force`; none when step t was commanded already.
  std::vector<Command> CommandFreshest(long t, bool force, double step_s,
                                       const std::vector<bool>& link_down);

  // What keeps the next step's command back, for the log; empty when nothing does.
  std::string Blocker(long clock_step) const;

  // For the report: the links its gain row uses, what each did, the channel's view.
  const std::vector<int>& used_links() const { return used_; }
  const LinkRecord& record(int generator) const { return links_[generator]; }
  const NodeChannel& channel() const { return channel_; }
  long steps_commanded() const { return next_step_; }

 private:
  // Whether SG i's link has brought what step t would use.
  bool Fresh(int i, long t) const;
  bool Complete(long t, const std::vector<bool>& link_down) const;
  // Moves the channel to step t and returns its command.
  Command CommandStep(long t, double step_s);
  // The age of each used link's state at step t; returns the oldest.
  double Record(long t, double step_s);

  int index_;
  NodeChannel channel_;
  Eigen::RowVectorXd gain_row_;
  unsigned version_ = 0;
  std::vector<int> used_;
  std::vector<LinkRecord> links_;
  Delays delays_;
  long next_step_ = 0;
};

}  // namespace wadc::agent
