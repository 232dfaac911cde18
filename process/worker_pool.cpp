#include "process/worker_pool.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "comm/comm_error.hpp"

namespace wadc::process {

WorkerPool::WorkerPool(WorkerPoolOptions options) : options_(std::move(options)) {}

double WorkerPool::SecondsSince(Clock::time_point t) const {
  return std::chrono::duration<double>(options_.now() - t).count();
}

std::vector<std::string> WorkerPool::Serving() const {
  std::vector<std::string> names;
  for (const auto& [name, w] : serving_) names.push_back(name);
  return names;
}

void WorkerPool::AwaitWorkers(WorkerLink& link) {
  const Clock::time_point t0 = options_.now();
  while (static_cast<int>(serving_.size()) < options_.workers) {
    if (SecondsSince(t0) > options_.startup_timeout_s) {
      throw comm::CommunicationError(fmt::format(
          "{}: {} of {} {}s ready after {} s ({})", options_.client, serving_.size(),
          options_.workers, options_.kind, options_.startup_timeout_s, options_.how_to_start));
    }
    link.Poll(*this);
    Admit(link.Matched());
  }
  spdlog::info("{}: {}s {}", options_.client, options_.kind, fmt::join(Serving(), ", "));
}

void WorkerPool::Run(WorkerLink& link, std::size_t jobs) {
  pending_.clear();
  queue_.clear();
  for (auto& [name, w] : serving_) w.under_way = 0;
  for (std::size_t job = 0; job < jobs; ++job) {
    pending_.emplace(next_request_, Pending{job, ""});
    queue_.push_back(next_request_++);
  }
  progress_ = options_.now();
  Dispatch(link);
  while (!pending_.empty()) {
    link.Poll(*this);
    Admit(link.Matched());
    DropSilent();
    Dispatch(link);
    if (!pending_.empty() && SecondsSince(progress_) > options_.result_timeout_s) {
      ThrowUnanswered();
    }
  }
}

std::optional<std::size_t> WorkerPool::Answered(std::uint64_t request, const std::string& worker) {
  if (dropped_.erase(worker) > 0) {
    joining_.erase(worker);
    serving_[worker];
    spdlog::info("{}: {} {} answers again", options_.client, options_.kind, worker);
  }
  if (const auto w = serving_.find(worker); w != serving_.end()) w->second.heard = options_.now();
  const auto it = pending_.find(request);
  if (it == pending_.end()) return std::nullopt;  // a repeat, or another batch's
  const Pending answered = it->second;
  pending_.erase(it);
  if (answered.worker.empty()) {
    queue_.erase(std::find(queue_.begin(), queue_.end(), request));
  } else if (const auto w = serving_.find(answered.worker); w != serving_.end()) {
    --w->second.under_way;
  }
  progress_ = options_.now();
  return answered.job;
}

void WorkerPool::Said(const std::string& worker, WorkerSays says, const std::string& message) {
  if (says == WorkerSays::kReady) {
    if (!Serves(worker)) joining_.insert(worker);
    return;
  }
  joining_.erase(worker);
  if (!Serves(worker)) return;
  Drop(worker, says == WorkerSays::kDone ? "left" : "failed: " + message);
}

// Requests to a worker whose reader the client's writer has not matched yet would be lost:
// a joiner waits for one more match on both topics than there are workers serving.
void WorkerPool::Admit(int matched) {
  while (!joining_.empty() && matched > static_cast<int>(serving_.size())) {
    const std::string worker = *joining_.begin();
    joining_.erase(joining_.begin());
    if (Serves(worker)) continue;  // readmitted by an answer meanwhile
    dropped_.erase(worker);
    serving_[worker].heard = options_.now();
    spdlog::info("{}: {} {} joins", options_.client, options_.kind, worker);
  }
}

// The queue's requests to the workers in turn, each up to its share under way.
void WorkerPool::Dispatch(WorkerLink& link) {
  if (!queue_.empty() && serving_.empty()) ThrowNoneLeft("");
  const int cap = options_.under_way_per_worker;
  bool sent = true;
  while (!queue_.empty() && sent) {
    sent = false;
    for (auto& [name, w] : serving_) {
      if (queue_.empty()) break;
      if (cap > 0 && w.under_way >= cap) continue;
      const std::uint64_t request = queue_.front();
      queue_.pop_front();
      Pending& p = pending_.at(request);
      p.worker = name;
      if (w.under_way++ == 0) w.heard = options_.now();
      link.Send(request, p.job, name);
      sent = true;
    }
  }
}

// When every worker with requests under way is silent, the fault is not one worker's:
// they keep their requests until the result timeout.
void WorkerPool::DropSilent() {
  std::vector<std::string> silent;
  for (const auto& [name, w] : serving_) {
    if (w.under_way > 0 && SecondsSince(w.heard) > options_.silence_before_reassign_s) {
      silent.push_back(name);
    }
  }
  if (silent.empty() || silent.size() == serving_.size()) return;
  for (const std::string& worker : silent) Drop(worker, "went silent");
  progress_ = options_.now();
}

// The worker's pending requests back to the front of the queue, in request order.
void WorkerPool::Drop(const std::string& worker, const std::string& how) {
  serving_.erase(worker);
  dropped_.insert(worker);
  std::vector<std::uint64_t> back;
  for (auto& [request, p] : pending_) {
    if (p.worker != worker) continue;
    p.worker.clear();
    back.push_back(request);
  }
  queue_.insert(queue_.begin(), back.begin(), back.end());
  if (!pending_.empty() && serving_.empty()) ThrowNoneLeft(worker + " " + how);
  spdlog::warn("{}: {} {} {}; its {} request(s) under way go to {}", options_.client, options_.kind,
               worker, how, back.size(), fmt::join(Serving(), ", "));
}

std::set<std::string> WorkerPool::WorkersWithPending() const {
  std::set<std::string> workers;
  for (const auto& [request, p] : pending_) {
    if (!p.worker.empty()) workers.insert(p.worker);
  }
  return workers;
}

void WorkerPool::ThrowNoneLeft(const std::string& why) const {
  throw comm::CommunicationError(fmt::format("{}: no {} left{}", options_.client, options_.kind,
                                             why.empty() ? "" : " (" + why + ")"));
}

void WorkerPool::ThrowUnanswered() const {
  throw comm::CommunicationError(fmt::format(
      "{}: {} request(s) unanswered for {} s by {}(s) {}", options_.client, pending_.size(),
      options_.result_timeout_s, options_.kind, fmt::join(WorkersWithPending(), ", ")));
}

}  // namespace wadc::process
