// Cyber perturbations of the WAMS at the receiver (core/control/wams_attack.hpp): what each
// attack does to the states a control node holds, against the same channel unattacked,
// and the checks that refuse a sample as a lost packet would be (hold the last good one).
#include <gtest/gtest.h>

#include <vector>

#include "core/control/wams_channel.hpp"
#include "tests/test_paths.hpp"

namespace wadc {
namespace {

constexpr int kSteps = 20;

ChannelModel Links() {  // WSCC 9: three SGs, G1's link 3 steps, G2's none, G3's 5
  ChannelModel m;
  m.delay_steps = {3, 0, 5};
  m.loss_probability = {0, 0, 0};
  return m;
}

WamsAttack On(int generator, WamsAttack::Kind kind, long first, long last) {
  WamsAttack a;
  a.kind = kind;
  a.generator = generator;
  a.first_step = first;
  a.last_step = last;
  return a;
}

// Node `node`'s held 4 states of SG `g` after each step, PMU states x_t = t + 1 (a ramp, so
// that every step's sample differs), and the channel at the end.
struct Held {
  std::vector<Eigen::Vector4d> states;
  LinkTampering tampering;
};
Held HeldThrough(ChannelModel m, int node, int g) {
  const Case c = LoadCase(test::Wscc9());
  WamsChannel channel(ControlNodes(c, true), std::move(m), 3);
  Held h;
  for (int t = 0; t < kSteps; ++t) {
    channel.Publish(Eigen::VectorXd::Constant(12, t + 1.0));
    h.states.push_back(channel.Received(node).segment<4>(4 * g));
  }
  h.tampering = channel.node(node).Tampering(g);
  return h;
}

TEST(WamsAttack, ABiasIsAddedInItsWindowOnlyAndNeverToTheOwnSg) {
  ChannelModel attacked = Links();
  WamsAttack bias = On(0, WamsAttack::Kind::kBias, 5, 8);
  bias.amount << 0.1, -0.2, 0.3, -0.4;
  attacked.attacks = {bias};
  const Held clean = HeldThrough(Links(), 1, 0), got = HeldThrough(attacked, 1, 0);
  for (int t = 0; t < kSteps; ++t) {
    const long sent = t - 3;  // node 1 holds G1's state of 3 steps ago
    const Eigen::Vector4d expected =
        clean.states[t] + (sent >= 5 && sent <= 8 ? bias.amount : Eigen::Vector4d::Zero());
    EXPECT_TRUE(got.states[t].isApprox(expected)) << "step " << t;
  }
  EXPECT_EQ(got.tampering.attacked, 4);
  const Held own_clean = HeldThrough(Links(), 0, 0),
             own = HeldThrough(attacked, 0, 0);  // node 0 is G1's own
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(own.states[t], own_clean.states[t]);
}

TEST(WamsAttack, DenialOfServiceHoldsTheLastSampleBeforeIt) {
  ChannelModel attacked = Links();
  attacked.attacks = {On(2, WamsAttack::Kind::kDenial, 4, 9)};
  const Held got = HeldThrough(attacked, 1, 2), clean = HeldThrough(Links(), 1, 2);
  for (int t = 0; t < kSteps; ++t) {
    const long sent = t - 5;
    const Eigen::Vector4d expected = sent >= 4 && sent <= 9 ? clean.states[5 + 3] : clean.states[t];
    EXPECT_EQ(got.states[t], expected) << "step " << t;  // held: G3's sample of step 3
  }
}

TEST(WamsAttack, ATimestampMovedForwardIsAReplayOfThatLag) {
  ChannelModel stamped = Links(), replayed = Links();
  WamsAttack stamp = On(0, WamsAttack::Kind::kTimestamp, 6, 12),
             replay = On(0, WamsAttack::Kind::kReplay, 6, 12);
  stamp.steps = replay.steps = 2;
  stamped.attacks = {stamp};
  replayed.attacks = {replay};
  const Held a = HeldThrough(stamped, 1, 0), b = HeldThrough(replayed, 1, 0),
             clean = HeldThrough(Links(), 1, 0);
  for (int t = 0; t < kSteps; ++t) {
    EXPECT_EQ(a.states[t], b.states[t]) << "step " << t;
    const long sent = t - 3;
    if (sent >= 6 && sent <= 12) {
      EXPECT_EQ(a.states[t], clean.states[t - 2]) << "the state of 2 steps before";
    }
  }
}

TEST(WamsAttack, ATimestampMovedBackIsRefusedAsStale) {
  ChannelModel stamped = Links(), denied = Links();
  WamsAttack stamp = On(0, WamsAttack::Kind::kTimestamp, 6, 12);
  stamp.steps = -2;
  stamped.attacks = {stamp};
  denied.attacks = {On(0, WamsAttack::Kind::kDenial, 6, 12)};
  const Held a = HeldThrough(stamped, 1, 0), b = HeldThrough(denied, 1, 0);
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(a.states[t], b.states[t]) << "step " << t;
  EXPECT_EQ(a.tampering.stale, 7);
}

TEST(SampleChecks, ASampleOutOfBoundsIsHeldLikeALostOne) {
  ChannelModel attacked = Links(), denied = Links();
  WamsAttack bias = On(0, WamsAttack::Kind::kBias, 6, 12);
  bias.amount << 0.0, 50.0, 0.0, 0.0;  // an omega no machine reaches
  attacked.attacks = {bias};
  attacked.checks.max_abs << 100.0, 30.0, 100.0, 100.0;
  denied.attacks = {On(0, WamsAttack::Kind::kDenial, 6, 12)};
  denied.checks = attacked.checks;
  const Held a = HeldThrough(attacked, 1, 0), b = HeldThrough(denied, 1, 0);
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(a.states[t], b.states[t]) << "step " << t;
  EXPECT_EQ(a.tampering.out_of_bounds, 7);
  EXPECT_EQ(a.tampering.too_fast, 0);
}

TEST(SampleChecks, ALinkSlowerThanTheWaitTimeIsRefusedAsStale) {
  // Node 1 (G2's) takes G1's samples 3 steps old and G3's 5 steps old: a wait time of 4
  // steps lets G1's through and refuses every one of G3's, which holds the operating point.
  ChannelModel waited = Links();
  waited.checks.wait_steps = 4;
  const Held g1 = HeldThrough(waited, 1, 0), g1_clean = HeldThrough(Links(), 1, 0);
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(g1.states[t], g1_clean.states[t]) << "step " << t;
  EXPECT_EQ(g1.tampering.stale, 0);
  const Held g3 = HeldThrough(waited, 1, 2);
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(g3.states[t], Eigen::Vector4d::Zero()) << "step " << t;
  EXPECT_EQ(g3.tampering.stale, kSteps - 5) << "each of the samples sent at steps 0..14";
  // At exactly the link's delay the samples are not stale: the limit is inclusive.
  waited.checks.wait_steps = 5;
  EXPECT_EQ(HeldThrough(waited, 1, 2).tampering.stale, 0);
  // Its own SG is measured at the node and never refused, whatever the wait time.
  waited.checks.wait_steps = 0;
  const Held own = HeldThrough(waited, 2, 2), own_clean = HeldThrough(Links(), 2, 2);
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(own.states[t], own_clean.states[t]) << "step " << t;
}

TEST(SampleChecks, ASampleAgedInTheTransportIsStaleAtItsStep) {
  // Delays in the transport (the model's are zero): the node holds each link's newest
  // sample, and one that comes 3 steps after it was taken is refused with a wait of 2 steps.
  const Case c = LoadCase(test::Wscc9());
  ChannelModel ideal = IdealChannel(3);
  ideal.checks.wait_steps = 2;
  NodeChannel node(ControlNodes(c, true)[1], 1, ideal, 3);
  node.Receive(0, 10, Eigen::Vector4d::Constant(1.0));
  node.AdvanceToNewest(12);  // 2 steps old: taken
  EXPECT_EQ(node.HeldStep(0), 10);
  node.Receive(0, 11, Eigen::Vector4d::Constant(2.0));
  node.AdvanceToNewest(14);  // 3 steps old: stale, the one of step 10 held
  EXPECT_EQ(node.HeldStep(0), 10);
  EXPECT_EQ(node.held().segment<4>(0), Eigen::Vector4d::Constant(1.0));
  EXPECT_EQ(node.Tampering(0).stale, 1);
  EXPECT_TRUE(node.HasNewer(0)) << "refused, but arrived: no step waits for it";
  // Its own SG's sample (node 1 is G2's) is never refused, however old.
  node.Receive(1, 10, Eigen::Vector4d::Constant(5.0));
  node.AdvanceToNewest(14);
  EXPECT_EQ(node.HeldStep(1), 10);
  EXPECT_EQ(node.Tampering(1).stale, 0);
}

TEST(SampleChecks, ASampleRefusedOnArrivalIsCountedAndNotWaitedFor) {
  const Case c = LoadCase(test::Wscc9());
  NodeChannel node(ControlNodes(c, true)[1], 1, IdealChannel(3), 3);
  node.Receive(0, 10, Eigen::Vector4d::Constant(1.0));
  node.AdvanceToNewest(10);
  node.ReceiveStale(0, 11);
  EXPECT_TRUE(node.HasNewer(0));  // as for one refused at its step
  node.AdvanceToNewest(12);
  EXPECT_EQ(node.HeldStep(0), 10);
  EXPECT_EQ(node.Tampering(0).stale, 1);
  EXPECT_FALSE(node.HasArrived(0, 11)) << "its state never held";
}

TEST(SampleChecks, AnAgeOnArrivalIsAgainstTheWaitTimeInWholeSteps) {
  SampleChecks checks;
  EXPECT_FALSE(checks.LateOnArrival(1e9, 0.01)) << "no wait time: nothing is late";
  checks.wait_steps = 12;  // a wait time of 0.129 s in 0.01 s steps
  EXPECT_FALSE(checks.LateOnArrival(0.119, 0.01));
  EXPECT_TRUE(checks.LateOnArrival(0.125, 0.01)) << "within 0.129 s, but past its whole steps";
}

TEST(SampleChecks, ARampFasterThanAStateCanChangeIsRefused) {
  ChannelModel attacked = Links(), denied = Links();
  WamsAttack ramp = On(0, WamsAttack::Kind::kRamp, 6, 12);
  ramp.amount << 0.0, 2.0, 0.0, 0.0;  // per step, on top of the true change of 1 a step
  attacked.attacks = {ramp};
  attacked.checks.max_change_per_step = Eigen::Vector4d::Constant(1.5);
  denied.attacks = {On(0, WamsAttack::Kind::kDenial, 6, 12)};
  denied.checks = attacked.checks;
  const Held a = HeldThrough(attacked, 1, 0), b = HeldThrough(denied, 1, 0);
  for (int t = 0; t < kSteps; ++t) EXPECT_EQ(a.states[t], b.states[t]) << "step " << t;
  EXPECT_EQ(a.tampering.too_fast, 7);
  // Without the check the ramp goes through.
  ChannelModel unchecked = Links();
  unchecked.attacks = {ramp};
  EXPECT_NE(HeldThrough(unchecked, 1, 0).states[12], b.states[12]);
}

}  // namespace
}  // namespace wadc
