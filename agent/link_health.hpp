// Which WAMS links an agent's actuators stop waiting for: a PMU that stays behind the others
// for half the command deadline is down, so that grid_sim does not see this agent miss its
// deadline because another process died; its link is back once its PMU has caught up with
// the newest step any link brought. A stall of the whole run (no newer sample from anyone)
// takes no link down. No DDS: the agent's loop feeds it the samples' steps and the time.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace wadc::agent {

class LinkHealth {
 public:
  using Clock = std::chrono::steady_clock;

  // `name`: the agent's, for the log. Every SG's link is watched until Watch says otherwise.
  LinkHealth(std::string name, int num_generators, double command_deadline_s);

  // Only these SGs' links are watched: the others' PMU frames do not come to this agent
  // (its areas do not communicate with theirs), so they are never behind, never down.
  void Watch(const std::vector<int>& generators);

  // SG `generator`'s PMU sent a sample of `step`.
  void MarkAlive(int generator, long step);
  // Takes down the links behind the others for longer than half the command deadline.
  void Check(Clock::time_point now);

  // Per SG: whether its link is down.
  const std::vector<bool>& down() const { return down_; }

 private:
  std::string name_;
  double command_deadline_s_;
  std::vector<long> newest_step_;  // per SG: the newest step received
  long newest_step_any_ = -1;      // of any SG
  std::vector<std::optional<Clock::time_point>> behind_since_;
  std::vector<bool> down_;
  std::vector<bool> watched_;
};

}  // namespace wadc::agent
