// Helm safety checks and the backseat link state machine (polling, rate limit, ACKs, retries,
// watchdog), all with injected time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "iver3_interface/protocol/frontseat_link.h"
#include "iver3_interface/protocol/helm_safety.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;

namespace {
NavSnapshot nav(double t, double depth, std::optional<double> alt) {
  NavSnapshot n;
  n.stamp_s = t;
  n.depth_m = depth;
  n.altitude_m = alt;
  return n;
}
HelmRequest hds(double t, double heading_deg, double depth, double speed) {
  HelmRequest r;
  r.stamp_s = t;
  r.heading_rad = heading_deg * kDegToRad;
  r.depth_m = depth;
  r.speed_mps = speed;
  return r;
}
HelmRequest fins(double t, double elevator_deg, double prop) {
  HelmRequest r;
  r.kind = HelmRequest::Kind::kFinsProp;
  r.stamp_s = t;
  r.fins_rad = {{0, 0, elevator_deg * kDegToRad, elevator_deg * kDegToRad}};
  r.prop_rad_s = prop;
  return r;
}
const double kNan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST(HelmSafety, AcceptsSaneRequest) {
  HelmLimits l;
  auto d = checkHelmRequest(hds(100, 90, 5, 1.5), nav(100, 4, 20.0), l, 100.2);
  EXPECT_TRUE(d.accepted) << d.reason;
  EXPECT_EQ(d.reason, "ok");
}

TEST(HelmSafety, RefusesNanStaleFutureAndBounds) {
  HelmLimits l;
  const auto n = nav(100, 4, 20.0);
  auto why = [&](const HelmRequest& r) { return checkHelmRequest(r, n, l, 100.0).reason; };
  EXPECT_EQ(why(hds(100, kNan, 5, 1)), "nan");
  EXPECT_EQ(why(hds(100, 90, kNan, 1)), "nan");
  EXPECT_EQ(why(hds(kNan, 90, 5, 1)), "nan");
  EXPECT_EQ(why(fins(100, kNan, 10)), "nan");
  EXPECT_EQ(why(hds(96, 90, 5, 1)), "stale_command");
  EXPECT_EQ(why(hds(101, 90, 5, 1)), "future_command");
  EXPECT_EQ(why(hds(100, 90, -1, 1)), "depth_above_min");
  EXPECT_EQ(why(hds(100, 90, 51, 1)), "depth_below_max");
  EXPECT_EQ(why(hds(100, 90, 5, 3.0)), "speed_limit");
  EXPECT_EQ(why(hds(100, 90, 5, -0.1)), "speed_limit");
  auto p = hds(100, 90, 5, 1);
  p.max_pitch_rad = 40 * kDegToRad;
  EXPECT_EQ(why(p), "pitch_limit");
  EXPECT_EQ(why(fins(100, 20, 10)), "fin_limit");
  EXPECT_EQ(why(fins(100, 5, 500)), "prop_limit");
}

TEST(HelmSafety, RefusesSeabedButAllowsClimbing) {
  HelmLimits l;  // min_altitude 2 m
  // Depth 10 m, altitude 5 m: seabed at 15 m; deepest allowed set-point 13 m.
  const auto n = nav(100, 10, 5.0);
  EXPECT_TRUE(checkHelmRequest(hds(100, 0, 12.9, 1), n, l, 100).accepted);
  EXPECT_EQ(checkHelmRequest(hds(100, 0, 13.5, 1), n, l, 100).reason, "seabed_clearance");
  // Already too close (altitude 1 m): holding or descending is refused, climbing allowed.
  const auto close = nav(100, 10, 1.0);
  EXPECT_EQ(checkHelmRequest(hds(100, 0, 10, 1), close, l, 100).reason, "seabed_clearance");
  EXPECT_TRUE(checkHelmRequest(hds(100, 0, 8, 1), close, l, 100).accepted);
  // Direct mode: nose-down elevator (positive, FORMAT.md) with the prop ahead is a dive.
  EXPECT_EQ(checkHelmRequest(fins(100, 5, 50), close, l, 100).reason, "seabed_clearance");
  EXPECT_TRUE(checkHelmRequest(fins(100, -5, 50), close, l, 100).accepted);
  // No altimeter: only the absolute bound applies.
  EXPECT_TRUE(checkHelmRequest(hds(100, 0, 30, 1), nav(100, 10, std::nullopt), l, 100).accepted);
  EXPECT_EQ(checkHelmRequest(fins(100, 5, 50), nav(100, 50, std::nullopt), l, 100).reason,
            "max_depth");
}

TEST(HelmSafety, NeedsFreshNavigation) {
  HelmLimits l;
  NavSnapshot none;
  EXPECT_EQ(checkHelmRequest(hds(100, 0, 5, 1), none, l, 100).reason, "no_nav");
  EXPECT_EQ(checkHelmRequest(hds(100, 0, 5, 1), nav(97, 4, 20.0), l, 100).reason, "nav_stale");
  l.require_nav = false;
  EXPECT_TRUE(checkHelmRequest(hds(100, 0, 5, 1), none, l, 100).accepted);
}

// --- Link -----------------------------------------------------------------------------------
namespace {
OmpCommand neutralEncoder(const HelmRequest&) {
  return OmpCommand{};
}

ParseResult osiAt(double depth_ft, double alt_ft) {
  ProtocolOptions o;
  char b[200];
  std::snprintf(b, sizeof(b), "OSI,8080808080,N,0,41,-70,2,,N,%.1f,,,m,,90,%.1f,80,0", alt_ft,
                depth_ft);
  return parseBody(b, o);
}
ParseResult ack(int type, int status, int err) {
  return parseBody(
      "ACK," + std::to_string(type) + "," + std::to_string(status) + "," + std::to_string(err),
      ProtocolOptions());
}
int count(const std::vector<std::string>& v, const std::string& prefix) {
  int n = 0;
  for (const auto& s : v) n += s.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}
}  // namespace

TEST(FrontseatLink, PollsAtConfiguredRate) {
  LinkConfig c;
  c.poll_period_s = 0.1;
  FrontseatLink link(c, neutralEncoder);
  int polls = 0;
  for (int i = 0; i <= 100; ++i) polls += count(link.tick(1000.0 + i * 0.01), "$OSD");
  EXPECT_EQ(polls, 11);  // t = 0, 0.1, ..., 1.0
}

TEST(FrontseatLink, ForwardsAcceptedCommandWithKeepAliveAndRateLimit) {
  LinkConfig c;
  FrontseatLink link(c, neutralEncoder);
  link.onParsed(osiAt(10, 60), 100.0);
  EXPECT_TRUE(link.submit(hds(100.0, 90, 5, 1.0 * kKnotToMps * 2.5), 100.0).accepted);
  auto out = link.tick(100.0);
  ASSERT_EQ(count(out, "$OMS"), 1);
  EXPECT_EQ(out.back().substr(0, 24), "$OMS,90.0,5.0,15.0,2.5,5");  // default pitch 15 deg
  link.onParsed(ack(9, 0, 0), 100.05);
  // A burst of new requests is coalesced by the rate limit (0.2 s).
  link.submit(hds(100.05, 91, 5, 1), 100.05);
  link.submit(hds(100.1, 92, 5, 1), 100.1);
  EXPECT_EQ(count(link.tick(100.1), "$OMS"), 0);
  out = link.tick(100.2);
  ASSERT_EQ(count(out, "$OMS"), 1);
  EXPECT_EQ(out.back().substr(0, 10), "$OMS,92.0,");
  EXPECT_EQ(link.counters().commands_coalesced, 1u);
  link.onParsed(ack(9, 0, 0), 100.25);
  // Keep-alive once per resend period while the request is fresh and navigation too.
  link.onParsed(osiAt(10, 60), 100.9);
  EXPECT_EQ(count(link.tick(100.9), "$OMS"), 0);
  EXPECT_EQ(count(link.tick(101.2), "$OMS"), 1);
  EXPECT_TRUE(link.commanding());
}

TEST(FrontseatLink, WatchdogStopsOnStaleCommandOrNav) {
  LinkConfig c;
  FrontseatLink link(c, neutralEncoder);
  link.onParsed(osiAt(10, 60), 100.0);
  link.submit(hds(100.0, 90, 5, 1), 100.0);
  link.tick(100.0);
  link.onParsed(ack(9, 0, 0), 100.1);
  // Navigation keeps coming but the command ages past command_timeout_s (3 s).
  for (double t = 100.5; t < 104.0; t += 0.5) {
    link.onParsed(osiAt(10, 60), t);
    link.onParsed(ack(9, 0, 0), t);
    link.tick(t);
  }
  EXPECT_FALSE(link.commanding());
  EXPECT_EQ(link.lastReleaseReason(), "watchdog: command_stale");
  EXPECT_EQ(count(link.tick(104.0), "$OMS"), 0);

  // Stale navigation: a fresh command, then no $OSI for > 2 s.
  link.onParsed(osiAt(10, 60), 110.0);
  EXPECT_TRUE(link.submit(hds(110.0, 90, 5, 1), 110.0).accepted);
  link.tick(110.0);
  link.onParsed(ack(9, 0, 0), 110.1);
  link.submit(hds(112.0, 90, 5, 1), 112.0);  // still fresh nav at 112.0 (2.0 s)
  link.tick(112.5);
  EXPECT_FALSE(link.commanding());
  EXPECT_EQ(link.lastReleaseReason(), "watchdog: nav_stale");
  EXPECT_EQ(link.counters().watchdog_trips, 2u);
}

TEST(FrontseatLink, RetriesWithoutAckThenGivesUp) {
  LinkConfig c;
  c.ack_timeout_s = 0.5;
  c.max_retries = 2;
  c.resend_period_s = 100.0;  // isolate retries from keep-alives
  c.limits.command_timeout_s = 100.0;
  c.limits.require_nav = false;
  FrontseatLink link(c, neutralEncoder);
  link.submit(hds(0.0, 10, 2, 1), 0.0);
  int oms = 0;
  for (double t = 0.0; t < 3.0; t += 0.05) oms += count(link.tick(t), "$OMS");
  EXPECT_EQ(oms, 3);  // first send + 2 retries
  EXPECT_EQ(link.counters().retries, 2u);
  EXPECT_FALSE(link.commanding());
  EXPECT_EQ(link.lastReleaseReason(), "watchdog: no_ack");
}

TEST(FrontseatLink, NackReleasesSetpointAndOneShotsAreTracked) {
  LinkConfig c;
  c.limits.require_nav = false;
  FrontseatLink link(c, neutralEncoder);
  link.submit(fins(0.0, -3, 20), 0.0);
  auto out = link.tick(0.0);
  ASSERT_EQ(count(out, "$OMP,8080808080,00,2"), 1);
  link.onParsed(ack(10, 1, 26), 0.1);
  EXPECT_FALSE(link.commanding());
  EXPECT_EQ(link.lastReleaseReason(), "nack_26");
  auto ev = link.takeEvents();
  bool saw = false;
  for (const auto& e : ev) saw = saw || e.text.find("safety rule engaged") != std::string::npos;
  EXPECT_TRUE(saw);

  link.sendCommand(SentenceType::kOjw, serialize(OjwCommand{2}, c.proto), 1.0);
  EXPECT_EQ(count(link.tick(1.0), "$OJW,2"), 1);
  link.onParsed(ack(7, 0, 0), 1.1);
  EXPECT_EQ(count(link.tick(4.0), "$OJW"), 0);  // acknowledged: no retry
}

TEST(FrontseatLink, RefusalsAreCountedAndReported) {
  LinkConfig c;
  FrontseatLink link(c, neutralEncoder);
  EXPECT_EQ(link.submit(hds(0, 0, 5, 1), 0).reason, "no_nav");
  link.onParsed(osiAt(10, 60), 1.0);
  EXPECT_EQ(link.submit(hds(1.0, 0, kNan, 1), 1.0).reason, "nan");
  EXPECT_EQ(link.counters().commands_refused, 2u);
  EXPECT_EQ(link.takeEvents().size(), 2u);
  EXPECT_EQ(count(link.tick(1.0), "$OMS"), 0);
  link.onParsed(parseBody("garbage", c.proto), 1.0);
  EXPECT_EQ(link.counters().rx_bad, 1u);
}

TEST(FrontseatLink, SwitchingKindNeverRetriesTheOldSetpoint) {
  LinkConfig c;
  c.ack_timeout_s = 0.3;
  c.limits.require_nav = false;
  FrontseatLink link(c, neutralEncoder);
  link.submit(hds(0.0, 10, 2, 1), 0.0);
  link.tick(0.0);
  link.submit(fins(0.25, 0, 10), 0.25);
  int oms = 0;
  for (double t = 0.25; t < 1.5; t += 0.05) oms += count(link.tick(t), "$OMS");
  EXPECT_EQ(oms, 0);
}
