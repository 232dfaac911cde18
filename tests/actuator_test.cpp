// The actuator and the link health of an agent, without DDS: samples in, commands out, each
// command checked against what the channel model says the node holds (u_l = -K_l x~).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "agent/actuator.hpp"
#include "agent/link_health.hpp"
#include "core/control/wams_channel.hpp"
#include "core/error.hpp"

namespace wadc::agent {
namespace {

constexpr int kSgs = 3;
constexpr double kStep = 0.01;
const std::vector<bool> kAllUp(kSgs, false);

// SG i's states at step t: distinct for every (i, t).
Eigen::Vector4d State(int i, long t) {
  return Eigen::Vector4d(1.0 + i + 0.01 * t, -0.5 * i + 0.03 * t, 0.2 * t, 1.0 - 0.1 * i);
}

// A row of K that uses SGs 1 and 2 and not SG 0.
std::vector<double> GainRow() { return {0, 0, 0, 0, 0.7, -1.3, 2.1, 0.4, -0.9, 0.5, 1.7, -0.2}; }

// -K_l x~ with x~ holding SG 1's state of step t1 and SG 2's of t2 (-1: the operating point).
double Expected(long t1, long t2) {
  const std::vector<double> k = GainRow();
  double u = 0.0;
  for (int q = 0; q < kStates; ++q) {
    if (t1 >= 0) u -= k[4 + q] * State(1, t1)(q);
    if (t2 >= 0) u -= k[8 + q] * State(2, t2)(q);
  }
  return u;
}

// A VSC's node: every SG's state reaches it over a link.
const ControlNode kVsc{"V1.dP", 1, -1};

ChannelModel Delays(std::vector<int> steps) {
  ChannelModel m = IdealChannel(kSgs);
  m.delay_steps = std::move(steps);
  return m;
}

Actuator Make(const ChannelModel& m, Actuator::Delays delays = Actuator::Delays::kInModel) {
  Actuator a(kVsc, kSgs, m, kSgs, delays);
  a.SetGainRow(GainRow(), 1);
  return a;
}

void Receive(Actuator& a, int sg, long t) { a.Receive(sg, t, State(sg, t), true); }

// The one command expected (a NaN one when there is not exactly one).
Command One(const std::vector<Command>& c) {
  EXPECT_EQ(c.size(), 1u);
  return c.size() == 1 ? c.front() : Command{-1, std::nan(""), 0.0};
}

// Ideal links, SG 1's and 2's samples of step 0 in, step 0 commanded.
Actuator AtStepOne() {
  Actuator a = Make(IdealChannel(kSgs));
  Receive(a, 1, 0);
  Receive(a, 2, 0);
  EXPECT_DOUBLE_EQ(One(a.CommandUpTo(0, kStep, kAllUp)).value, Expected(0, 0));
  return a;
}

TEST(Actuator, LockstepWaitsForTheLinksItsRowUses) {
  Actuator a = Make(Delays({0, 2, 1}));  // h = 2 steps for SG 1, 1 for SG 2
  // Step 0 holds the samples of steps -2 and -1: none is sent, the operating point.
  Command c = One(a.CommandUpTo(1, kStep, kAllUp));
  EXPECT_EQ(c.step, 0);
  EXPECT_EQ(c.value, 0.0);
  // Step 1 waits for SG 2's sample of step 0 (SG 0, unused, is never waited for).
  EXPECT_EQ(a.Blocker(1), "V1.dP step 1 waits for SG 2's sample of step 0");
  Receive(a, 2, 0);
  c = One(a.CommandUpTo(1, kStep, kAllUp));
  EXPECT_EQ(c.step, 1);
  EXPECT_DOUBLE_EQ(c.value, Expected(-1, 0));
  // Step 2 needs SG 1's sample of step 0 and SG 2's of step 1; one alone is not enough.
  Receive(a, 1, 0);
  EXPECT_TRUE(a.CommandUpTo(2, kStep, kAllUp).empty());
  Receive(a, 2, 1);
  c = One(a.CommandUpTo(2, kStep, kAllUp));
  EXPECT_DOUBLE_EQ(c.value, Expected(0, 1));
  EXPECT_DOUBLE_EQ(c.oldest_sample_age_s, 2 * kStep);
  // Nothing past the clock's step, however complete.
  Receive(a, 1, 1);
  Receive(a, 2, 2);
  EXPECT_TRUE(a.CommandUpTo(2, kStep, kAllUp).empty());
  EXPECT_EQ(a.steps_commanded(), 3);
}

TEST(Actuator, SkippedSampleIsHeldLikeALostOne) {
  Actuator a = Make(Delays({0, 0, 1}));
  Receive(a, 1, 0);
  Receive(a, 1, 1);
  Receive(a, 2, 0);
  ASSERT_EQ(a.CommandUpTo(1, kStep, kAllUp).size(), 2u);  // steps 0 and 1
  // Step 2 would hold SG 2's sample of step 1; the link brought step 2's first, so step 1's
  // never comes (a link delivers in order): step 2 goes on with step 0's.
  Receive(a, 1, 2);
  Receive(a, 2, 2);
  EXPECT_DOUBLE_EQ(One(a.CommandUpTo(2, kStep, kAllUp)).value, Expected(2, 0));
  EXPECT_EQ(a.record(2).down, 1);
  EXPECT_EQ(a.record(1).down, 0);
}

TEST(Actuator, LinkDownIsNotWaitedForAndComesBack) {
  Actuator a = AtStepOne();
  // SG 2's PMU falls silent: while its link is up, step 1 waits; once down, it holds step 0's.
  Receive(a, 1, 1);
  EXPECT_TRUE(a.CommandUpTo(1, kStep, kAllUp).empty());
  const Command c = One(a.CommandUpTo(1, kStep, {false, false, true}));
  EXPECT_DOUBLE_EQ(c.value, Expected(1, 0));
  EXPECT_DOUBLE_EQ(c.oldest_sample_age_s, kStep);
  // Back: its sample of step 2 is used again, and waited for.
  Receive(a, 1, 2);
  EXPECT_TRUE(a.CommandUpTo(2, kStep, kAllUp).empty());
  Receive(a, 2, 2);
  EXPECT_DOUBLE_EQ(One(a.CommandUpTo(2, kStep, kAllUp)).value, Expected(2, 2));
  EXPECT_EQ(a.record(2).down, 1);
}

TEST(Actuator, InvalidOrNanSampleIsHeldLikeALostOne) {
  Actuator a = AtStepOne();
  // Step 1: SG 2's sample flagged invalid. Step 2: flagged valid, with a NaN state. Both
  // arrived (nothing is waited for), and both leave step 0's state held.
  Receive(a, 1, 1);
  a.Receive(2, 1, State(2, 1), false);
  EXPECT_DOUBLE_EQ(One(a.CommandUpTo(1, kStep, kAllUp)).value, Expected(1, 0));
  Receive(a, 1, 2);
  a.Receive(2, 2, Eigen::Vector4d(1.0, std::nan(""), 0.0, 0.0), true);
  const Command c = One(a.CommandUpTo(2, kStep, kAllUp));
  EXPECT_DOUBLE_EQ(c.value, Expected(2, 0));
  EXPECT_DOUBLE_EQ(c.oldest_sample_age_s, 2 * kStep);
  EXPECT_EQ(a.record(2).down, 0);
}

TEST(Actuator, ASampleLateOnArrivalIsRefusedButItsOwnSgsIsTaken) {
  // Node G2's (index 1) with G2 and G3 used: late samples of G3 are refused and not waited
  // for; a late one of its own G2 is taken, and its quality flag still holds.
  const ControlNode g2{"G2.dV", 1, 1};
  Actuator a(g2, 1, IdealChannel(kSgs), kSgs, Actuator::Delays::kInTransport);
  a.SetGainRow(GainRow(), 1);
  Receive(a, 1, 0);
  Receive(a, 2, 0);
  EXPECT_DOUBLE_EQ(One(a.CommandFreshest(0, false, kStep, kAllUp)).value, Expected(0, 0));
  a.ReceiveLate(2, 1, State(2, 1), true);
  a.ReceiveLate(1, 1, State(1, 1), true);
  const Command c = One(a.CommandFreshest(1, false, kStep, kAllUp));  // nothing waited for
  EXPECT_DOUBLE_EQ(c.value, Expected(1, 0));
  EXPECT_EQ(a.channel().Tampering(2).stale, 1);
  EXPECT_EQ(a.channel().Tampering(1).stale, 0);
  a.ReceiveLate(1, 2, State(1, 2), false);  // its own, flagged invalid: held like a lost one
  Receive(a, 2, 2);
  EXPECT_DOUBLE_EQ(One(a.CommandFreshest(2, false, kStep, kAllUp)).value, Expected(1, 2));
}

TEST(Actuator, RealtimeCommandsFromTheFreshestSamples) {
  // Delays in the transport: the model's are zero, each link's newest sample is the one.
  Actuator a = Make(IdealChannel(kSgs), Actuator::Delays::kInTransport);
  for (long t : {3, 4, 5}) Receive(a, 1, t);
  Receive(a, 2, 4);
  Command c = One(a.CommandFreshest(5, false, kStep, kAllUp));
  EXPECT_EQ(c.step, 5);
  EXPECT_DOUBLE_EQ(c.value, Expected(5, 4));
  EXPECT_DOUBLE_EQ(c.oldest_sample_age_s, kStep);
  EXPECT_TRUE(a.CommandFreshest(5, true, kStep, kAllUp).empty());  // commanded already
  // Step 6 with nothing newer: it waits, until half a step has passed (`force`).
  EXPECT_TRUE(a.CommandFreshest(6, false, kStep, kAllUp).empty());
  EXPECT_DOUBLE_EQ(One(a.CommandFreshest(6, true, kStep, kAllUp)).value, Expected(5, 4));
  EXPECT_EQ(a.record(1).down, 1);
  // Fallen behind: the clock's newest step, the ones between skipped; a sample sent after
  // that step is not used yet.
  Receive(a, 1, 8);
  Receive(a, 2, 9);
  Receive(a, 2, 12);
  c = One(a.CommandFreshest(9, false, kStep, kAllUp));
  EXPECT_EQ(c.step, 9);
  EXPECT_DOUBLE_EQ(c.value, Expected(8, 4));
}

// Every sample in on time, through delays and losses: the commands are those of core's
// in-process channel, the one `wadc simulate` uses.
TEST(Actuator, LockstepEqualsTheInProcessChannel) {
  ChannelModel m = Delays({1, 3, 2});
  m.loss_probability = {0.2, 0.3, 0.25};
  m.seed = 11;
  const std::vector<ControlNode> nodes = {{"G1.dV", 1, 0}, {"G3.dV", 2, 2}, kVsc};
  Eigen::MatrixXd k(3, 4 * kSgs);
  for (int l = 0; l < 3; ++l) {
    for (int j = 0; j < 4 * kSgs; ++j) k(l, j) = std::sin(1.0 + l + 0.37 * j);
  }
  WamsChannel in_process(nodes, m, kSgs);
  std::vector<Actuator> actuators;
  for (int l = 0; l < 3; ++l) {
    actuators.emplace_back(nodes[l], l, m, kSgs, Actuator::Delays::kInModel);
    const Eigen::RowVectorXd row = k.row(l);  // K is column-major: copy the row out
    actuators.back().SetGainRow(std::vector<double>(row.data(), row.data() + row.size()), 1);
  }
  for (long t = 0; t < 60; ++t) {
    Eigen::VectorXd x(4 * kSgs);
    for (int i = 0; i < kSgs; ++i) x.segment<4>(4 * i) = State(i, t);
    in_process.Publish(x);
    const Eigen::VectorXd u = StructuredControl(k, in_process);
    for (int l = 0; l < 3; ++l) {
      for (int i = 0; i < kSgs; ++i) Receive(actuators[l], i, t);
      EXPECT_DOUBLE_EQ(One(actuators[l].CommandUpTo(t, kStep, kAllUp)).value, u(l))
          << "node " << l << " step " << t;
    }
  }
  EXPECT_GT(actuators[2].channel().LostPackets(1), 0);
}

TEST(Actuator, RefusesARowOfTheWrongSize) {
  Actuator a(kVsc, kSgs, IdealChannel(kSgs), kSgs, Actuator::Delays::kInModel);
  EXPECT_THROW(a.SetGainRow({1.0, 2.0}, 1), InputError);
  EXPECT_FALSE(a.has_policy());
}

TEST(LinkHealth, DownAfterHalfTheDeadlineBehindAndBackWhenCaughtUp) {
  using namespace std::chrono_literals;
  LinkHealth links("area-1", kSgs, 1.0);  // command deadline 1 s: down after 0.5 s behind
  for (int g = 0; g < kSgs; ++g) links.MarkAlive(g, 5);
  const LinkHealth::Clock::time_point t0{};
  links.Check(t0 + 10s);  // a stall of the whole run takes no link down
  EXPECT_EQ(links.down(), kAllUp);
  links.MarkAlive(0, 6);
  links.MarkAlive(2, 6);
  links.Check(t0 + 20s);
  links.Check(t0 + 20s + 400ms);
  EXPECT_FALSE(links.down()[1]);
  links.Check(t0 + 20s + 600ms);
  EXPECT_EQ(links.down(), (std::vector<bool>{false, true, false}));
  links.MarkAlive(1, 5);  // an old sample: still behind
  EXPECT_TRUE(links.down()[1]);
  links.MarkAlive(1, 6);
  EXPECT_EQ(links.down(), kAllUp);
}

TEST(LinkHealth, ALinkNotWatchedIsNeverDown) {
  using namespace std::chrono_literals;
  LinkHealth links("area-3", kSgs, 1.0);
  links.Watch({0, 2});  // SG 1's frames do not come to this agent: it never sends any
  const LinkHealth::Clock::time_point t0{};
  for (long step = 0; step < 10; ++step) {
    links.MarkAlive(0, step);
    links.MarkAlive(2, step);
    links.Check(t0 + step * 1s);
  }
  EXPECT_EQ(links.down(), kAllUp);
  links.MarkAlive(0, 10);  // a watched link behind still goes down
  links.Check(t0 + 20s);
  links.Check(t0 + 21s);
  EXPECT_EQ(links.down(), (std::vector<bool>{false, false, true}));
}

}  // namespace
}  // namespace wadc::agent
