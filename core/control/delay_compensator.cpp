#include "core/control/delay_compensator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "core/control/structured_gain.hpp"
#include "core/error.hpp"
#include "core/models/machine_model.hpp"

namespace wadc {

std::vector<int> EstimatedDelaySteps(const ChannelModel& channel,
                                     const DelayCompensatorSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> error(-spec.max_relative_error, spec.max_relative_error);
  std::vector<int> out;
  for (int h : channel.delay_steps) {
    const double e = error(rng);  // drawn for every link, so one link's delay leaves the others'
    out.push_back(static_cast<int>(std::lround(h * (1.0 + e))));
  }
  return out;
}

DelayCompensator::DelayCompensator(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd k,
                                   std::vector<int> estimated_delay_steps)
    : a_(std::move(a)),
      b_(std::move(b)),
      k_(std::move(k)),
      estimated_delay_(std::move(estimated_delay_steps)) {
  if (b_.rows() != a_.rows() || k_.rows() != b_.cols() || k_.cols() != a_.rows() ||
      static_cast<int>(estimated_delay_.size()) * kWadcStatesPerGenerator != a_.rows()) {
    throw InputError("delay compensator: A, B, K and the delay estimates do not fit together");
  }
}

void DelayCompensator::Start(const WamsChannel& channel) {
  const int nodes = static_cast<int>(k_.rows());
  const int ng = static_cast<int>(estimated_delay_.size());
  for (int l = 0; l < nodes; ++l) {
    int d = 0;
    for (int i = 0; i < ng; ++i) {
      if (i != channel.node(l).node().generator) d = std::max(d, estimated_delay_[i]);
    }
    horizon_.push_back(d);
  }
  const int d_max = *std::max_element(horizon_.begin(), horizon_.end());
  a_power_.push_back(Eigen::MatrixXd::Identity(a_.rows(), a_.cols()));
  for (int d = 1; d <= d_max; ++d) a_power_.push_back(a_ * a_power_.back());
  seen_.assign(nodes, std::vector<std::vector<Sample>>(ng));
  held_step_.assign(nodes, std::vector<long>(ng, -1));
  predictions_.assign(nodes, Eigen::VectorXd::Zero(a_.rows()));
}

// A new sample held by node l is filed under the step the node believes it was taken at:
// its time tag shifted by the error of the link's delay estimate.
void DelayCompensator::Store(int node, const NodeChannel& channel) {
  constexpr int s = kWadcStatesPerGenerator;
  for (int i = 0; i < static_cast<int>(estimated_delay_.size()); ++i) {
    const long sent = channel.HeldStep(i);
    if (sent <= held_step_[node][i]) continue;
    held_step_[node][i] = sent;
    const bool own = i == channel.node().generator;
    const long believed = sent + (own ? 0 : channel.DelaySteps(i) - estimated_delay_[i]);
    seen_[node][i].push_back({believed, channel.held().segment<s>(s * i)});
  }
}

// x-(tau): per SG the newest sample believed taken by step tau (the operating point before
// any); older ones are not needed again, as tau only grows.
Eigen::VectorXd DelayCompensator::Reconstruct(int node, long tau) {
  constexpr int s = kWadcStatesPerGenerator;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a_.rows());
  for (int i = 0; i < static_cast<int>(estimated_delay_.size()); ++i) {
    std::vector<Sample>& seen = seen_[node][i];
    std::size_t newest = 0;
    while (newest < seen.size() && seen[newest].believed_step <= tau) ++newest;
    if (newest == 0) continue;
    x.segment<s>(s * i) = seen[newest - 1].state;
    seen.erase(seen.begin(), seen.begin() + static_cast<long>(newest - 1));
  }
  return x;
}

Eigen::VectorXd DelayCompensator::InputResponse(long t, int d) const {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(a_.rows());
  for (long j = t - d; j < t; ++j) {
    c = a_ * c;
    if (j >= 0 && j < static_cast<long>(inputs_.size())) c.noalias() += b_ * inputs_[j];
  }
  return c;
}

Eigen::VectorXd DelayCompensator::Control(const WamsChannel& channel) {
  if (horizon_.empty()) Start(channel);
  constexpr int s = kWadcStatesPerGenerator;
  const long t = channel.step();
  std::map<int, Eigen::VectorXd> input_response;  // by D: nodes of equal D share it
  Eigen::VectorXd u(k_.rows());
  for (int l = 0; l < k_.rows(); ++l) {
    const NodeChannel& node = channel.node(l);
    Store(l, node);
    const int d = horizon_[l];
    auto c = input_response.find(d);
    if (c == input_response.end()) c = input_response.emplace(d, InputResponse(t, d)).first;
    Eigen::VectorXd& x = predictions_[l];
    x.noalias() = a_power_[d] * Reconstruct(l, t - d);
    x += c->second;
    const int own = node.node().generator;
    if (own >= 0) x.segment<s>(s * own) = node.held().segment<s>(s * own);
    u(l) = -k_.row(l).dot(x);
  }
  return u;
}

}  // namespace wadc
