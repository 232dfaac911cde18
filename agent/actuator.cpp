#include "agent/actuator.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace wadc::agent {

Actuator::Actuator(ControlNode node, int index, const ChannelModel& model, int num_generators,
                   Delays delays)
    : index_(index),
      channel_(std::move(node), index, model, num_generators),
      links_(num_generators),
      delays_(delays) {}

void Actuator::Receive(int generator, long sent, const Eigen::Vector4d& state, bool valid) {
  // A NaN state is what NodeChannel drops at Advance: held like a lost packet.
  channel_.Receive(generator, sent, valid ? state : Eigen::Vector4d::Constant(std::nan("")));
}

void Actuator::ReceiveLate(int generator, long sent, const Eigen::Vector4d& state, bool valid) {
  if (generator == channel_.node().generator) {
    Receive(generator, sent, state, valid);
  } else {
    channel_.ReceiveStale(generator, sent);
  }
}

void Actuator::ReceiveOwn(long step, const Eigen::Ref<const Eigen::VectorXd>& wadc_state) {
  const int g = channel_.node().generator;
  if (g < 0 || kStates * (g + 1) > wadc_state.size()) return;
  channel_.Receive(g, step, wadc_state.segment<kStates>(kStates * g));
}

void Actuator::SetGainRow(const std::vector<double>& row, unsigned version) {
  if (static_cast<int>(row.size()) != channel_.held().size()) {
    throw InputError("policy for " + channel_.node().id + ": " + std::to_string(row.size()) +
                     " gains, expected " + std::to_string(channel_.held().size()));
  }
  gain_row_ = Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<int>(row.size()));
  if (!gain_row_.allFinite()) {
    throw InputError("policy for " + channel_.node().id + ": a gain is not finite");
  }
  version_ = version;
  used_ = UsedLinks(gain_row_);
}

void Actuator::StartAt(long t0) {
  next_step_ = t0;
  channel_.StartAt(t0);
}

std::vector<Command> Actuator::CommandUpTo(long clock_step, double step_s,
                                           const std::vector<bool>& link_down) {
  std::vector<Command> out;
  while (next_step_ <= clock_step && Complete(next_step_, link_down)) {
    out.push_back(CommandStep(next_step_, step_s));
    ++next_step_;
  }
  return out;
}

std::vector<Command> Actuator::CommandFreshest(long t, bool force, double step_s,
                                               const std::vector<bool>& link_down) {
  if (next_step_ > t) return {};
  next_step_ = t;
  return CommandUpTo(t, step_s, force ? std::vector<bool>(link_down.size(), true) : link_down);
}

std::string Actuator::Blocker(long clock_step) const {
  if (next_step_ > clock_step) return "";
  for (int i : used_) {
    if (!channel_.HasArrived(i, next_step_)) {
      return channel_.node().id + " step " + std::to_string(next_step_) + " waits for SG " +
             std::to_string(i) + "'s sample of step " +
             std::to_string(next_step_ - channel_.DelaySteps(i));
    }
  }
  return "";
}

bool Actuator::Fresh(int i, long t) const {
  return delays_ == Delays::kInTransport ? channel_.HasNewer(i) : channel_.HasArrived(i, t);
}

bool Actuator::Complete(long t, const std::vector<bool>& link_down) const {
  return std::all_of(used_.begin(), used_.end(), [&](int i) {
    return link_down[i] || Fresh(i, t) ||
           (delays_ == Delays::kInModel && channel_.WasSkipped(i, t));
  });
}

Command Actuator::CommandStep(long t, double step_s) {
  for (int i : used_) links_[i].down += !Fresh(i, t);
  if (delays_ == Delays::kInTransport) {
    channel_.AdvanceToNewest(t);
  } else {
    channel_.Advance(t);
  }
  Command c;
  c.step = t;
  c.value = ControlInput(gain_row_, channel_);
  c.oldest_sample_age_s = Record(t, step_s);
  return c;
}

double Actuator::Record(long t, double step_s) {
  double oldest = 0.0;
  for (int i : used_) {
    LinkRecord& r = links_[i];
    const long held = channel_.HeldStep(i);
    ++r.used;
    if (held < 0) continue;  // nothing received yet: the operating point, no sample's age
    const double age = static_cast<double>(t - held) * step_s;
    ++r.aged;
    r.age_sum_s += age;
    r.age_min_s = std::min(r.age_min_s, age);
    r.age_max_s = std::max(r.age_max_s, age);
    oldest = std::max(oldest, age);
  }
  return oldest;
}

}  // namespace wadc::agent
