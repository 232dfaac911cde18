#include "core/control/wams_channel.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/models/machine_model.hpp"
#include "core/seeding.hpp"

namespace wadc {

int ChannelModel::max_delay_steps() const {
  return delay_steps.empty() ? 0 : *std::max_element(delay_steps.begin(), delay_steps.end());
}

ChannelModel SampleChannel(const std::vector<LinkSpec>& links, double step_s, std::uint64_t seed) {
  ChannelModel m;
  m.seed = seed;
  std::mt19937_64 rng(seed);
  for (const LinkSpec& link : links) {
    std::uniform_real_distribution<double> uniform(link.min_delay_s, link.max_delay_s);
    m.delay_steps.push_back(static_cast<int>(std::lround(uniform(rng) / step_s)));
    m.loss_probability.push_back(link.loss_probability);
  }
  return m;
}

ChannelModel SampleChannel(int num_generators, double max_delay_s, double step_s,
                           double loss_probability, std::uint64_t seed) {
  return SampleChannel(std::vector<LinkSpec>(num_generators, {0.0, max_delay_s, loss_probability}),
                       step_s, seed);
}

ChannelModel DrawChannel(const ChannelSpec& spec, double step_s) {
  if (spec.links.empty() && !spec.qos_file.empty()) {
    throw InputError(spec.qos_file +
                     ": the link profiles were not read (comm::LoadRunScenario "
                     "reads a scenario's channel.qos)");
  }
  ChannelModel m = SampleChannel(spec.links, step_s, spec.seed);
  m.slot_losses = spec.slot_losses;
  return m;
}

ChannelModel IdealChannel(int num_generators) {
  ChannelModel m;
  m.delay_steps.assign(num_generators, 0);
  m.loss_probability.assign(num_generators, 0.0);
  return m;
}

bool PacketLost(const ChannelModel& channel, int node, int generator, long t) {
  const double p = channel.loss_probability[generator];
  if (p <= 0.0) return false;
  std::uint64_t h = SplitMix64(channel.seed);
  if (!channel.slot_losses) {
    h = SplitMix64(h ^ static_cast<std::uint64_t>(node));
    h = SplitMix64(h ^ static_cast<std::uint64_t>(generator));
  }
  h = SplitMix64(h ^ static_cast<std::uint64_t>(t));
  const double u = static_cast<double>(h >> 11) * 0x1.0p-53;  // uniform in [0, 1)
  return u < p;
}

NodeChannel::NodeChannel(ControlNode node, int node_index, const ChannelModel& model,
                         int num_generators)
    : node_(std::move(node)),
      node_index_(node_index),
      model_(model),
      depth_(model.max_delay_steps() + 1),
      ring_(Eigen::MatrixXd::Zero(kWadcStatesPerGenerator * num_generators, depth_)),
      ring_step_(static_cast<std::size_t>(num_generators) * depth_, -1),
      held_(Eigen::VectorXd::Zero(kWadcStatesPerGenerator * num_generators)),
      held_step_(num_generators, -1),
      lost_(num_generators, 0),
      newest_(num_generators, -1),
      tampering_(num_generators),
      examined_(num_generators, -1),
      history_steps_(num_generators, 0),
      history_(num_generators) {
  for (const WamsAttack& a : model.attacks) {
    if (a.generator < 0 || a.generator >= num_generators) {
      throw std::invalid_argument("NodeChannel: an attack on SG " + std::to_string(a.generator) +
                                  " of " + std::to_string(num_generators));
    }
    history_steps_[a.generator] = std::max(history_steps_[a.generator], a.LagSteps());
  }
  if (static_cast<int>(model.delay_steps.size()) != num_generators ||
      static_cast<int>(model.loss_probability.size()) != num_generators) {
    throw std::invalid_argument("NodeChannel: the channel model has " +
                                std::to_string(model.delay_steps.size()) + " links for " +
                                std::to_string(num_generators) + " SGs");
  }
}

int NodeChannel::DelaySteps(int generator) const {
  return generator == node_.generator ? 0 : model_.delay_steps[generator];
}

void NodeChannel::Receive(int generator, long sent,
                          const Eigen::Ref<const Eigen::VectorXd>& state) {
  newest_[generator] = std::max(newest_[generator], sent);
  if (history_steps_[generator] > 0) {
    std::map<long, Eigen::Vector4d>& h = history_[generator];
    h[sent] = state;
    while (!h.empty() && h.begin()->first < sent - history_steps_[generator] - depth_)
      h.erase(h.begin());
  }
  long& slot_step = ring_step_[static_cast<std::size_t>(generator) * depth_ + sent % depth_];
  if (sent < slot_step) return;  // a late duplicate of a sample already replaced
  slot_step = sent;
  ring_.block(kWadcStatesPerGenerator * generator, sent % depth_, kWadcStatesPerGenerator, 1) =
      state;
}

void NodeChannel::ReceiveStale(int generator, long sent) {
  ++tampering_[generator].stale;
  newest_[generator] = std::max(newest_[generator], sent);
  examined_[generator] = std::max(examined_[generator], sent);
}

bool NodeChannel::HasArrived(int generator, long t) const {
  const long sent = SentFor(generator, t);
  return sent < start_step_ ||
         ring_step_[static_cast<std::size_t>(generator) * depth_ + sent % depth_] == sent;
}

void NodeChannel::Advance(long t) {
  constexpr int s = kWadcStatesPerGenerator;
  const int num_generators = static_cast<int>(model_.delay_steps.size());
  for (int i = 0; i < num_generators; ++i) {
    const long sent = SentFor(i, t);
    if (sent < start_step_) continue;  // nothing has arrived yet: still the operating point
    if (!HasArrived(i, t)) continue;   // not (yet) here: hold, as for a lost one
    if (i != node_.generator && PacketLost(model_, node_index_, i, sent)) {
      ++lost_[i];
      continue;  // hold the last one
    }
    Eigen::Vector4d sample = ring_.block<s, 1>(s * i, sent % depth_);
    if (!Take(i, sent, t, &sample)) continue;
    held_.segment<s>(s * i) = sample;
    held_step_[i] = sent;
  }
}

const WamsAttack* NodeChannel::AttackOn(int generator, long sent) const {
  if (generator == node_.generator) return nullptr;  // measured here, not over the WAMS
  for (const WamsAttack& a : model_.attacks) {
    if (a.Touches(generator, sent)) return &a;
  }
  return nullptr;
}

bool NodeChannel::Take(int generator, long sent, long t, Eigen::Vector4d* sample) {
  LinkTampering& count = tampering_[generator];
  if (const WamsAttack* a = AttackOn(generator, sent)) {
    ++count.attacked;
    switch (a->kind) {
      case WamsAttack::Kind::kBias:
        *sample += a->amount;
        break;
      case WamsAttack::Kind::kRamp:
        *sample += static_cast<double>(sent - a->first_step + 1) * a->amount;
        break;
      case WamsAttack::Kind::kDenial:
        return false;
      case WamsAttack::Kind::kReplay:
      case WamsAttack::Kind::kTimestamp: {
        if (a->kind == WamsAttack::Kind::kTimestamp && a->steps < 0) {
          ++count.stale;  // it carries an older stamp than the step asks for: refused
          return false;
        }
        const auto recorded = history_[generator].find(sent - a->LagSteps());
        if (recorded == history_[generator].end()) return false;  // nothing that old to send
        *sample = recorded->second;
        break;
      }
    }
  }
  if (!sample->allFinite()) return false;
  if (generator == node_.generator) return true;
  if (model_.checks.Late(t - sent)) {
    ++count.stale;  // past the wait time: as good as lost
    return false;
  }
  constexpr int s = kWadcStatesPerGenerator;
  const long since = held_step_[generator] < 0 ? 1 : sent - held_step_[generator];
  switch (model_.checks.Check(*sample, held_.segment<s>(s * generator), since)) {
    case SampleChecks::Verdict::kGood:
      return true;
    case SampleChecks::Verdict::kOutOfBounds:
      ++count.out_of_bounds;
      return false;
    case SampleChecks::Verdict::kTooFast:
      ++count.too_fast;
      return false;
  }
  return false;
}

void NodeChannel::AdvanceToNewest(long t) {
  constexpr int s = kWadcStatesPerGenerator;
  for (int i = 0; i < static_cast<int>(newest_.size()); ++i) {
    const long sent = newest_[i];
    if (sent < 0 || sent > t || !HasNewer(i) || sent == examined_[i]) continue;
    if (ring_step_[static_cast<std::size_t>(i) * depth_ + sent % depth_] != sent) continue;
    examined_[i] = sent;  // taken or refused once
    Eigen::Vector4d sample = ring_.block<s, 1>(s * i, sent % depth_);
    if (!Take(i, sent, t, &sample)) continue;
    held_.segment<s>(s * i) = sample;
    held_step_[i] = sent;
  }
}

double ControlInput(const Eigen::Ref<const Eigen::RowVectorXd>& gain_row,
                    const NodeChannel& channel) {
  return -gain_row.dot(channel.held());
}

WamsChannel::WamsChannel(const std::vector<ControlNode>& nodes, ChannelModel model,
                         int num_generators)
    : model_(std::move(model)), num_generators_(num_generators) {
  for (std::size_t l = 0; l < nodes.size(); ++l) {
    nodes_.emplace_back(nodes[l], static_cast<int>(l), model_, num_generators);
  }
}

void WamsChannel::Publish(const Eigen::VectorXd& x) {
  ++t_;
  constexpr int s = kWadcStatesPerGenerator;
  for (NodeChannel& node : nodes_) {
    for (int i = 0; i < num_generators_; ++i) node.Receive(i, t_, x.segment<s>(s * i));
    node.Advance(t_);
  }
}

Eigen::VectorXd StructuredControl(const Eigen::MatrixXd& k, const WamsChannel& channel) {
  Eigen::VectorXd u(k.rows());
  for (int l = 0; l < k.rows(); ++l) u(l) = ControlInput(k.row(l), channel.node(l));
  return u;
}

}  // namespace wadc
