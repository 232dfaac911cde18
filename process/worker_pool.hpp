// The client's side of a worker service (the trainer's rollouts, a sweep's scenario runs):
// which workers serve, which requests each has under way, and what to do when a worker
// joins, leaves or falls silent. A batch's jobs are numbered requests addressed to one
// worker each; the results depend on the request alone, so a request of a worker that left
// can go to any other with the same outcome. What goes on the wire, and what a result
// means, is the client's (WorkerLink); the pool knows only request numbers and names.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace wadc::process {

class WorkerPool;

// What a worker says of itself (its status sample).
enum class WorkerSays { kReady, kDone, kFailed };

// The client's endpoints, as the pool uses them.
class WorkerLink {
 public:
  virtual ~WorkerLink() = default;
  // Writes job `job` of the batch as request `request` addressed to `worker` (again,
  // addressed to another, when the pool reassigns it).
  virtual void Send(std::uint64_t request, std::size_t job, const std::string& worker) = 0;
  // Waits at most one poll for the workers' samples, and hands them to the pool: each
  // result to Answered, each status of a worker of the pool's kind to Said.
  virtual void Poll(WorkerPool& pool) = 0;
  // Workers matched on both the request and the result topic: the fewer of the two.
  virtual int Matched() const = 0;
};

struct WorkerPoolOptions {
  using Clock = std::chrono::steady_clock;
  std::string client;        // "trainer", "sweep": the log lines' and errors' first word
  std::string kind;          // "rollout worker", "scenario worker"
  std::string how_to_start;  // the hint of the error when too few come
  int workers = 1;           // AwaitWorkers waits for this many
  // Requests under way per worker; 0: a batch goes out at once, spread in turn.
  int under_way_per_worker = 0;
  // A worker with requests under way that answered nothing for this long is taken for
  // gone, its requests go to the others (while one that is not silent serves); a live
  // worker answers in well under a second. One taken for gone by mistake serves again
  // when it answers.
  double silence_before_reassign_s = 5.0;
  double startup_timeout_s = 60.0;  // AwaitWorkers: the longest wait for `workers`
  double result_timeout_s = 60.0;   // Run: the longest wait for any new result
  std::function<Clock::time_point()> now = Clock::now;
};

class WorkerPool {
 public:
  explicit WorkerPool(WorkerPoolOptions options);

  // Until `workers` workers serve; throws CommunicationError naming how many came.
  void AwaitWorkers(WorkerLink& link);

  // Sends jobs 0 .. jobs - 1 and returns once each is answered (the link hands each new
  // answer's job to the client). Throws CommunicationError when no worker is left, or
  // when no result came for result_timeout_s.
  void Run(WorkerLink& link, std::size_t jobs);

  // For WorkerLink::Poll. A result of request `request` from `worker`: its job when the
  // request was pending (the first answer), none when it is a repeat or of another batch.
  // A worker taken for gone that answers serves again.
  std::optional<std::size_t> Answered(std::uint64_t request, const std::string& worker);
  // A worker's status: ready (it joins once the client's endpoints matched it, or waits
  // again), done or failed (it leaves, its requests go to the others).
  void Said(const std::string& worker, WorkerSays says, const std::string& message);

  bool Serves(const std::string& worker) const { return serving_.count(worker) > 0; }
  std::vector<std::string> Serving() const;

 private:
  using Clock = WorkerPoolOptions::Clock;
  struct Worker {
    int under_way = 0;
    Clock::time_point heard;  // its last result, or when it got work while it had none
  };
  struct Pending {
    std::size_t job;
    std::string worker;  // empty: queued
  };

  double SecondsSince(Clock::time_point t) const;
  void Admit(int matched);
  void Dispatch(WorkerLink& link);
  void DropSilent();
  void Drop(const std::string& worker, const std::string& how);
  std::set<std::string> WorkersWithPending() const;
  [[noreturn]] void ThrowNoneLeft(const std::string& why) const;
  [[noreturn]] void ThrowUnanswered() const;

  WorkerPoolOptions options_;
  std::map<std::string, Worker> serving_;     // by name: the order requests go out in
  std::set<std::string> dropped_;             // taken for gone
  std::set<std::string> joining_;             // ready, not yet matched
  std::map<std::uint64_t, Pending> pending_;  // by request number
  std::deque<std::uint64_t> queue_;           // pending, to send, in request order
  std::uint64_t next_request_ = 0;
  Clock::time_point progress_;  // the batch's start, its last new result or reassignment
};

}  // namespace wadc::process
