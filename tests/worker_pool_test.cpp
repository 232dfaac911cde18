// The worker pool of the trainer's and the sweep's services (process/worker_pool.hpp) on a
// fake link: workers that answer what is addressed to them, or fall silent, or come late,
// and a fake clock that a poll moves by 100 ms, so that the pool's 5 s of silence pass
// without waiting. Each job of a batch must reach the client once, whatever the workers do.
#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <utility>

#include "comm/comm_error.hpp"
#include "process/worker_pool.hpp"

namespace wadc::process {
namespace {

using Clock = WorkerPoolOptions::Clock;
using std::chrono::seconds;
constexpr auto kPollTime = std::chrono::milliseconds(100);

class FakeLink final : public WorkerLink {
 public:
  struct Worker {
    bool answers = true;  // false: killed, or cut off
    std::deque<std::uint64_t> inbox;
  };
  struct Sent {
    std::uint64_t request;
    std::size_t job;
    std::string worker;
    Clock::time_point at;
  };

  void Send(std::uint64_t request, std::size_t job, const std::string& worker) override {
    sent.push_back({request, job, worker, now});
    Worker& w = workers[worker];
    w.inbox.push_back(request);
    most_under_way = std::max(most_under_way, w.inbox.size());
  }

  // 100 ms pass; the test's script runs; the statuses said since go to the pool, and each
  // worker that answers answers up to answers_per_poll of its requests, oldest first.
  void Poll(WorkerPool& pool) override {
    now += kPollTime;
    ++polls;
    if (script) script(pool);
    for (const auto& [worker, says] : std::exchange(statuses, {})) pool.Said(worker, says, "");
    for (auto& [name, w] : workers) {
      for (int n = 0; n < answers_per_poll && w.answers && !w.inbox.empty(); ++n) {
        const std::uint64_t request = w.inbox.front();
        w.inbox.pop_front();
        if (const auto job = pool.Answered(request, name)) ++answered[*job];
      }
    }
  }

  int Matched() const override { return matched; }

  // A worker that says it is ready, its endpoints matched.
  void Start(const std::string& name) {
    workers[name];
    statuses.emplace_back(name, WorkerSays::kReady);
    ++matched;
  }
  std::vector<Sent> SentTo(const std::string& worker) const {
    std::vector<Sent> to;
    for (const Sent& s : sent) {
      if (s.worker == worker) to.push_back(s);
    }
    return to;
  }
  // Each of jobs 0 .. jobs - 1 reached the client once.
  void ExpectEachAnsweredOnce(std::size_t jobs) const {
    ASSERT_EQ(answered.size(), jobs);
    for (const auto& [job, times] : answered) EXPECT_EQ(times, 1) << "job " << job;
  }

  Clock::time_point now{};
  int polls = 0;
  int matched = 0;
  int answers_per_poll = 1;
  std::map<std::string, Worker> workers;
  std::vector<std::pair<std::string, WorkerSays>> statuses;  // said, for the next poll
  std::vector<Sent> sent;
  std::size_t most_under_way = 0;
  std::map<std::size_t, int> answered;      // job -> times handed to the client
  std::function<void(WorkerPool&)> script;  // what happens at each poll
};

WorkerPoolOptions OptionsOn(FakeLink& link, int workers, int under_way_per_worker = 0) {
  WorkerPoolOptions o;
  o.client = "test";
  o.kind = "worker";
  o.how_to_start = "start them";
  o.workers = workers;
  o.under_way_per_worker = under_way_per_worker;
  o.startup_timeout_s = 30.0;
  o.result_timeout_s = 30.0;
  o.now = [&link] { return link.now; };
  return o;
}

// A pool serving the `workers` started on `link`.
WorkerPool Started(FakeLink& link, const std::vector<std::string>& workers, int under_way = 0) {
  for (const std::string& w : workers) link.Start(w);
  WorkerPool pool(OptionsOn(link, static_cast<int>(workers.size()), under_way));
  pool.AwaitWorkers(link);
  return pool;
}

TEST(WorkerPool, EachJobIsAnsweredOnceAndEveryWorkerServes) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1", "worker-2", "worker-3"});
  EXPECT_EQ(pool.Serving(), (std::vector<std::string>{"worker-1", "worker-2", "worker-3"}));
  pool.Run(link, 10);
  link.ExpectEachAnsweredOnce(10);
  EXPECT_EQ(link.sent.size(), 10u);  // none sent twice
  for (const auto& [name, w] : link.workers) EXPECT_FALSE(link.SentTo(name).empty()) << name;
  // The next batch's requests are new numbers: the last batch's answers are not its own.
  const std::uint64_t first_of_next = link.sent.back().request + 1;
  link.answered.clear();
  pool.Run(link, 4);
  link.ExpectEachAnsweredOnce(4);
  EXPECT_GE(link.sent[10].request, first_of_next);
}

TEST(WorkerPool, NoWorkerHasMoreThanItsShareUnderWay) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1", "worker-2"}, 2);
  pool.Run(link, 9);
  link.ExpectEachAnsweredOnce(9);
  EXPECT_EQ(link.most_under_way, 2u);
}

// A killed worker says nothing: after 5 s of silence with requests under way, its requests
// go to the worker that still answers, and the batch completes.
TEST(WorkerPool, ASilentWorkersRequestsGoToTheOthers) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1", "worker-2"});
  link.workers["worker-2"].answers = false;
  pool.Run(link, 6);
  link.ExpectEachAnsweredOnce(6);
  EXPECT_FALSE(pool.Serves("worker-2"));
  const auto to_killed = link.SentTo("worker-2");
  ASSERT_EQ(to_killed.size(), 3u);
  for (const auto& first : to_killed) {
    const auto again = std::find_if(link.sent.begin(), link.sent.end(), [&](const auto& s) {
      return s.request == first.request && s.worker == "worker-1";
    });
    ASSERT_NE(again, link.sent.end()) << "request " << first.request << " not reassigned";
    EXPECT_GE(again->at - first.at, seconds(5));  // the silence the pool allows
  }
}

// When every worker with requests is silent, the fault is not one worker's: none is taken
// for gone, and the batch ends on the result timeout.
TEST(WorkerPool, WhenAllAreSilentTheyKeepTheirRequestsUntilTheTimeout) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1", "worker-2"});
  for (auto& [name, w] : link.workers) w.answers = false;
  const Clock::time_point t0 = link.now;
  EXPECT_THROW(pool.Run(link, 4), comm::CommunicationError);
  EXPECT_EQ(link.sent.size(), 4u);
  EXPECT_GE(link.now - t0, seconds(30));
  EXPECT_TRUE(pool.Serves("worker-1") && pool.Serves("worker-2"));
}

// A worker that says it is ready joins once the client's endpoints have matched it (one
// more match than there are workers), not before: requests to it would be lost.
TEST(WorkerPool, ALateWorkerJoinsOnceMatched) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1"}, 1);
  Clock::time_point matched_at{};
  link.script = [&](WorkerPool& p) {
    if (link.polls == 3) link.statuses.emplace_back("worker-2", WorkerSays::kReady);
    if (link.polls == 6) {
      EXPECT_FALSE(p.Serves("worker-2"));  // ready, not matched
    }
    if (link.polls == 8) ++link.matched, matched_at = link.now;
  };
  pool.Run(link, 20);
  link.ExpectEachAnsweredOnce(20);
  EXPECT_TRUE(pool.Serves("worker-2"));
  const auto to_late = link.SentTo("worker-2");
  ASSERT_FALSE(to_late.empty());
  for (const auto& s : to_late) EXPECT_GE(s.at, matched_at);
}

// A worker taken for gone (silent for a while, not dead) that answers serves again.
TEST(WorkerPool, AWorkerTakenForGoneThatAnswersServesAgain) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1", "worker-2"});
  link.workers["worker-2"].answers = false;
  link.script = [&](WorkerPool& p) {
    if (!p.Serves("worker-2")) link.workers["worker-2"].answers = true;
  };
  pool.Run(link, 12);
  link.ExpectEachAnsweredOnce(12);
  EXPECT_TRUE(pool.Serves("worker-2"));
  const std::size_t before = link.SentTo("worker-2").size();
  link.answered.clear();
  pool.Run(link, 6);
  link.ExpectEachAnsweredOnce(6);
  EXPECT_GT(link.SentTo("worker-2").size(), before);
}

// A worker that says it stopped or failed leaves at once, its requests to the others with
// no silence first; one that says it is ready again joins again.
TEST(WorkerPool, AWorkerThatLeavesHandsItsRequestsOverAtOnce) {
  for (const WorkerSays says : {WorkerSays::kDone, WorkerSays::kFailed}) {
    FakeLink link;
    WorkerPool pool = Started(link, {"worker-1", "worker-2"});
    const int start = link.polls;
    link.script = [&](WorkerPool&) {
      if (link.polls == start + 2) {
        link.workers["worker-2"].answers = false;
        link.statuses.emplace_back("worker-2", says);
      }
    };
    const Clock::time_point t0 = link.now;
    pool.Run(link, 8);
    link.ExpectEachAnsweredOnce(8);
    EXPECT_FALSE(pool.Serves("worker-2"));
    for (const auto& s : link.SentTo("worker-1")) EXPECT_LT(s.at - t0, seconds(1));
    EXPECT_GT(link.SentTo("worker-1").size(), 4u);  // its own 4 and worker-2's left

    link.script = nullptr;
    link.statuses.emplace_back("worker-2", WorkerSays::kReady);
    link.workers["worker-2"].answers = true;
    link.answered.clear();
    pool.Run(link, 4);
    EXPECT_TRUE(pool.Serves("worker-2"));
  }
}

TEST(WorkerPool, NoWorkerLeftEndsTheBatch) {
  FakeLink link;
  WorkerPool pool = Started(link, {"worker-1"});
  link.script = [&](WorkerPool&) {
    link.workers["worker-1"].answers = false;
    link.statuses.emplace_back("worker-1", WorkerSays::kDone);
  };
  EXPECT_THROW(pool.Run(link, 3), comm::CommunicationError);
}

TEST(WorkerPool, TooFewWorkersByTheStartupTimeout) {
  FakeLink link;
  link.Start("worker-1");
  WorkerPool pool(OptionsOn(link, 2));
  try {
    pool.AwaitWorkers(link);
    FAIL() << "two workers awaited, one came";
  } catch (const comm::CommunicationError& e) {
    EXPECT_NE(std::string(e.what()).find("1 of 2 workers ready"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wadc::process
