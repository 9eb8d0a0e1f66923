#include <gtest/gtest.h>

#include <cmath>

#include "moos_bridge/core/helm_gate.h"

using namespace moos_bridge::core;
using moos_bridge::protocol::makeNotify;

namespace {
void desired(HelmGate* g, double hdg, double spd, double dep, double t) {
  g->onMail(makeNotify("DESIRED_HEADING", hdg, t), t);
  g->onMail(makeNotify("DESIRED_SPEED", spd, t), t);
  g->onMail(makeNotify("DESIRED_DEPTH", dep, t), t);
}

// Link up, IVPHELM_STATE DRIVE and fresh set-points at @p t: the gate's first forward is due.
void drive(HelmGate* g, double t) {
  g->setLink(true);
  g->onMail(makeNotify("IVPHELM_STATE", std::string("DRIVE"), t), t);
  desired(g, 10.0, 1.0, 2.0, t);
}
}  // namespace

TEST(Gate, ForwardsOnlyInDriveWithFreshValues) {
  HelmGate g{HelmGateConfig()};
  EXPECT_EQ(g.evaluate(0.0).kind, GateAction::kNone);
  EXPECT_EQ(g.reason(), "no_link");
  g.setLink(true);
  desired(&g, 270.0, 1.5, 8.0, 1.0);
  EXPECT_EQ(g.evaluate(1.0).kind, GateAction::kNone);
  EXPECT_EQ(g.reason(), "no_helm_state");
  g.onMail(makeNotify("IVPHELM_STATE", std::string("PARK"), 1.0), 1.0);
  EXPECT_EQ(g.evaluate(1.1).kind, GateAction::kNone);
  EXPECT_EQ(g.reason(), "helm_state");
  g.onMail(makeNotify("IVPHELM_STATE", std::string("DRIVE"), 1.0), 1.2);
  const auto a = g.evaluate(1.2);
  ASSERT_EQ(a.kind, GateAction::kForward);
  EXPECT_NEAR(a.setpoint.heading_rad, 1.5 * M_PI, 1e-12);  // 270 deg clockwise from north
  EXPECT_EQ(a.setpoint.speed_mps, 1.5);
  EXPECT_EQ(a.setpoint.depth_m, 8.0);
  EXPECT_EQ(a.setpoint.stamp_s, 1.0);  // receipt of the oldest value, not "now"
  EXPECT_TRUE(g.forwarding());
}

TEST(Gate, StaleValueReleasesOnce) {
  HelmGate g{HelmGateConfig()};
  drive(&g, 0.0);
  ASSERT_EQ(g.evaluate(0.1).kind, GateAction::kForward);
  // Heading and speed keep coming, depth stops: stale after 3 s.
  for (double t = 0.5; t <= 3.0; t += 0.5) {
    g.onMail(makeNotify("DESIRED_HEADING", 10.0, t), t);
    g.onMail(makeNotify("DESIRED_SPEED", 1.0, t), t);
    EXPECT_EQ(g.evaluate(t).kind, GateAction::kForward) << t;
  }
  const auto r = g.evaluate(3.01);
  ASSERT_EQ(r.kind, GateAction::kRelease);
  EXPECT_EQ(r.reason, "stale_depth");
  EXPECT_EQ(g.evaluate(3.2).kind, GateAction::kNone);  // released once, not every tick
  EXPECT_EQ(g.releases(), 1u);
  EXPECT_NEAR(g.age("DESIRED_DEPTH", 3.2), 3.2, 1e-12);
}

TEST(Gate, LeavingDriveAndLosingTheLinkRelease) {
  HelmGate g{HelmGateConfig()};
  drive(&g, 0.0);
  ASSERT_EQ(g.evaluate(0.0).kind, GateAction::kForward);
  g.onMail(makeNotify("IVPHELM_STATE", std::string("PARK"), 0.0), 0.1);
  auto r = g.evaluate(0.1);
  ASSERT_EQ(r.kind, GateAction::kRelease);
  EXPECT_EQ(r.reason, "helm_state");
  drive(&g, 0.2);
  ASSERT_EQ(g.evaluate(0.2).kind, GateAction::kForward);
  g.setLink(false);
  r = g.evaluate(0.3);
  ASSERT_EQ(r.kind, GateAction::kRelease);
  EXPECT_EQ(r.reason, "no_link");
  // Back up: old values were forgotten, so nothing is forwarded until fresh ones arrive.
  g.setLink(true);
  EXPECT_EQ(g.evaluate(0.4).kind, GateAction::kNone);
  EXPECT_EQ(g.reason(), "no_helm_state");
}

TEST(Gate, BadValuesAreRefusedAndCounted) {
  HelmGate g{HelmGateConfig()};
  g.setLink(true);
  g.onMail(makeNotify("IVPHELM_STATE", std::string("DRIVE"), 0.0), 0.0);
  g.onMail(makeNotify("IVPHELM_STATE", 1.0, 0.0), 0.0);  // a double: wrong type
  g.onMail(makeNotify("DESIRED_HEADING", NAN, 0.0), 0.0);
  g.onMail(makeNotify("DESIRED_SPEED", std::string("fast"), 0.0), 0.0);
  g.onMail(makeNotify("DESIRED_DEPTH", INFINITY, 0.0), 0.0);
  EXPECT_EQ(g.evaluate(0.0).kind, GateAction::kNone);
  EXPECT_EQ(g.reason(), "no_heading");
  EXPECT_EQ(g.refusals().at("not_finite:DESIRED_HEADING"), 1u);
  EXPECT_EQ(g.refusals().at("not_finite:DESIRED_DEPTH"), 1u);
  EXPECT_EQ(g.refusals().at("wrong_type:DESIRED_SPEED"), 1u);
  EXPECT_EQ(g.refusals().at("wrong_type:IVPHELM_STATE"), 1u);
  // A NaN after a good value does not replace it.
  desired(&g, 45.0, 1.0, 3.0, 1.0);
  g.onMail(makeNotify("DESIRED_HEADING", NAN, 1.1), 1.1);
  const auto a = g.evaluate(1.1);
  ASSERT_EQ(a.kind, GateAction::kForward);
  EXPECT_NEAR(a.setpoint.heading_rad, M_PI / 4, 1e-12);
}

TEST(Gate, ConfigurableStatesHeadingWrapAndKeepAlive) {
  HelmGateConfig c;
  c.drive_states = {"DRIVE", "DRIVE_SURVEY"};
  c.timeout_s = 1.0;
  c.forward_period_s = 0.5;
  HelmGate g(c);
  g.setLink(true);
  g.onMail(makeNotify("IVPHELM_STATE", std::string("DRIVE_SURVEY"), 0.0), 0.0);
  desired(&g, -90.0, 1.0, 2.0, 0.0);
  auto a = g.evaluate(0.0);
  ASSERT_EQ(a.kind, GateAction::kForward);
  EXPECT_NEAR(a.setpoint.heading_rad, 1.5 * M_PI, 1e-12);  // -90 deg -> 270 deg
  EXPECT_EQ(g.evaluate(0.2).kind, GateAction::kNone);      // nothing new, not yet due
  EXPECT_EQ(g.evaluate(0.6).kind, GateAction::kForward);   // keep-alive
  desired(&g, 720.0, 1.0, 2.0, 0.7);
  a = g.evaluate(0.7);
  ASSERT_EQ(a.kind, GateAction::kForward);
  EXPECT_NEAR(a.setpoint.heading_rad, 0.0, 1e-12);
  // A receipt "in the future" (local clock stepped back) counts as stale.
  EXPECT_EQ(g.evaluate(-5.0).kind, GateAction::kRelease);
}
