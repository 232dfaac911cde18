#include "agent/link_health.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace wadc::agent {

LinkHealth::LinkHealth(std::string name, int num_generators, double command_deadline_s)
    : name_(std::move(name)),
      command_deadline_s_(command_deadline_s),
      newest_step_(num_generators, -1),
      behind_since_(num_generators),
      down_(num_generators, false),
      watched_(num_generators, true) {}

void LinkHealth::Watch(const std::vector<int>& generators) {
  watched_.assign(watched_.size(), false);
  for (int g : generators) watched_[g] = true;
}

void LinkHealth::MarkAlive(int generator, long step) {
  newest_step_[generator] = std::max(newest_step_[generator], step);
  newest_step_any_ = std::max(newest_step_any_, step);
  if (down_[generator] && newest_step_[generator] >= newest_step_any_) {
    down_[generator] = false;
    spdlog::info("{}: the link of SG {} is back", name_, generator);
  }
}

void LinkHealth::Check(Clock::time_point now) {
  for (std::size_t g = 0; g < newest_step_.size(); ++g) {
    if (!watched_[g] || newest_step_[g] >= newest_step_any_) {
      behind_since_[g].reset();
      continue;
    }
    if (!behind_since_[g]) behind_since_[g] = now;
    const double behind_s = std::chrono::duration<double>(now - *behind_since_[g]).count();
    if (!down_[g] && behind_s > 0.5 * command_deadline_s_) {
      down_[g] = true;
      spdlog::warn(
          "{}: SG {}'s PMU is {:.2f} s behind the others: link down, holding its "
          "last state",
          name_, g, behind_s);
    }
  }
}

}  // namespace wadc::agent
