// Framing, checksum and per-sentence parse/serialize tests, including malformed input.
// Checksums were computed independently (Python XOR over the body) from protocols.md examples.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "iver3_interface/protocol/messages.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;

namespace {
ProtocolOptions rh(int v) {
  ProtocolOptions o;
  o.remote_helm_version = v;
  return o;
}
constexpr double kDeg = kDegToRad;

// Each malformed body (Remote Helm 5) against the reason its parser must give.
void expectReasons(const std::vector<std::pair<std::string, std::string>>& cases) {
  for (const auto& c : cases) EXPECT_EQ(parseBody(c.first, rh(5)).error, c.second) << c.first;
}
}  // namespace

// Checksum, framing, field splitting, strict numbers and the line framer are marine_io's
// (marine_io/test). Here: every Remote Helm sentence through parseLine, which uses them.
TEST(Framing, ErrorsComeFromTheSharedFramer) {
  EXPECT_EQ(parseLine("$ACK,9,0,0*5D", rh(5)).error, "checksum_mismatch");
  EXPECT_EQ(parseLine("ACK,9,0,0*5C", rh(5)).error, "no_dollar");
  EXPECT_EQ(parseLine("$ACK,9,0,0*5", rh(5)).error, "bad_checksum_field");
  EXPECT_EQ(parseLine(std::string("$ACK,9\x01,0,0"), rh(5)).error, "bad_character");
  ProtocolOptions strict = rh(5);
  strict.require_checksum = true;
  EXPECT_EQ(parseLine("$ACK,9,0,0", strict).error, "missing_checksum");
  auto ok = parseLine("$ACK,9,0,0*5c\r\n", strict);
  EXPECT_TRUE(ok.ok) << ok.error;
  EXPECT_TRUE(ok.had_checksum);
  EXPECT_TRUE(parseLine("$ACK,9,0,0", rh(5)).ok);
}

// --- $OSI -----------------------------------------------------------------------------------
const char* kOsiRh5 =
    "$OSI,8080808080,N,3,41.123456,-70.654321,2.50,123.4,N,32.8,P0,-14.5,survey1,600,271.3,"
    "10.00,87,0*3A";

TEST(Osi, ParsesFieldsByPositionRh5) {
  auto r = parseLine(kOsiRh5, rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.type, SentenceType::kOsi);
  const Osi& m = std::get<Osi>(r.data);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(m.fins_raw[i], 128);
  EXPECT_EQ(m.motor_raw, 128);
  EXPECT_EQ(m.mode, "N");
  EXPECT_EQ(m.next_wp, 3);
  EXPECT_DOUBLE_EQ(m.lat_deg, 41.123456);
  EXPECT_DOUBLE_EQ(m.lon_deg, -70.654321);
  EXPECT_NEAR(m.speed_mps, 2.5 * 1852.0 / 3600.0, 1e-12);  // knots
  EXPECT_DOUBLE_EQ(*m.dist_to_wp_m, 123.4);
  EXPECT_EQ(m.error, "N");
  EXPECT_NEAR(*m.altitude_m, 32.8 * 0.3048, 1e-12);  // feet by default
  EXPECT_DOUBLE_EQ(*m.park_time_s, 0.0);
  EXPECT_NEAR(*m.magdec_rad, -14.5 * kDeg, 1e-12);
  EXPECT_EQ(m.mission, "survey1");
  EXPECT_DOUBLE_EQ(*m.mission_time, 600.0);
  EXPECT_NEAR(m.heading_rad, 271.3 * kDeg, 1e-12);
  EXPECT_NEAR(m.depth_m, 10.0 * 0.3048, 1e-12);
  EXPECT_DOUBLE_EQ(*m.battery_pct, 87.0);
  EXPECT_EQ(*m.srp_active, "0");
}

TEST(Osi, Field16MeansSrpBeforeRh5) {
  auto r = parseLine(kOsiRh5, rh(4));
  ASSERT_TRUE(r.ok) << r.error;
  const Osi& m = std::get<Osi>(r.data);
  EXPECT_FALSE(m.battery_pct);
  EXPECT_EQ(*m.srp_active, "87");
}

TEST(Osi, ConfigurableUnitsAndRawActuators) {
  ProtocolOptions o = rh(5);
  o.osi_altitude_unit_m = 1.0;
  o.osi_depth_unit_m = 1.0;
  const std::string body = "OSI,FF0010807F,W,0,-33.5,151.25,0,,N,4.5,,,m,,359.9,2.5";
  auto r = parseBody(body, o);
  ASSERT_TRUE(r.ok) << r.error;
  const Osi& m = std::get<Osi>(r.data);
  EXPECT_EQ(m.fins_raw[0], 0xFF);
  EXPECT_EQ(m.fins_raw[1], 0x00);
  EXPECT_EQ(m.fins_raw[2], 0x10);
  EXPECT_EQ(m.fins_raw[3], 0x80);
  EXPECT_EQ(m.motor_raw, 0x7F);
  EXPECT_DOUBLE_EQ(*m.altitude_m, 4.5);
  EXPECT_DOUBLE_EQ(m.depth_m, 2.5);
  EXPECT_FALSE(m.dist_to_wp_m);
  EXPECT_FALSE(m.park_time_s);
  EXPECT_FALSE(m.battery_pct);
}

TEST(Osi, Malformed) {
  const ProtocolOptions o = rh(5);
  expectReasons({
      {"OSI,8080808080,N,3", "osi_too_few_fields"},
      {"OSI,80808080,N,3,41,-70,2,1,N,3,,1,m,1,90,1", "osi_actuators"},
      {"OSI,80808080GG,N,3,41,-70,2,1,N,3,,1,m,1,90,1", "osi_actuators"},
      {"OSI,8080808080,,3,41,-70,2,1,N,3,,1,m,1,90,1", "osi_mode"},
      {"OSI,8080808080,N,x,41,-70,2,1,N,3,,1,m,1,90,1", "osi_next_wp"},
      {"OSI,8080808080,N,3,91,-70,2,1,N,3,,1,m,1,90,1", "osi_lat"},
      {"OSI,8080808080,N,3,41,,2,1,N,3,,1,m,1,90,1", "osi_lon"},
      {"OSI,8080808080,N,3,41,-70,fast,1,N,3,,1,m,1,90,1", "osi_speed"},
      {"OSI,8080808080,N,3,41,-70,2,1,N,3,,1,m,1,nan,1", "osi_heading"},
      {"OSI,8080808080,N,3,41,-70,2,1,N,3,,1,m,1,90,", "osi_depth"},
      {"OSI,8080808080,N,3,41,-70,2,1,N,3x,,1,m,1,90,1", "osi_altitude"},
  });
  EXPECT_TRUE(parseBody("OSI,8080808080,N,3,41,-70,2,1,N,3,,1,m,1,90,1", o).ok);
}

// --- $C -------------------------------------------------------------------------------------
TEST(Compass, ParsesGobyExample) {
  auto r = parseLine("$C82.8P-3.89R-2.63T20.3D3.2*78", rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.type, SentenceType::kCompass);
  const Compass& c = std::get<Compass>(r.data);
  EXPECT_NEAR(c.heading_rad, 82.8 * kDeg, 1e-12);
  EXPECT_NEAR(c.pitch_rad, -3.89 * kDeg, 1e-12);
  EXPECT_NEAR(c.roll_rad, -2.63 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(*c.temp_c, 20.3);
  EXPECT_NEAR(*c.depth_m, 3.2 * 0.3048, 1e-12);
}

TEST(Compass, ToleratesOs5000ExtrasAndMissingTD) {
  auto r = parseBody("C10.0P1.0R2.0T3.0D4.0M50.1Mx1Ax0.1", rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  auto r2 = parseBody("C10.0P1.0R2.0", rh(5));
  ASSERT_TRUE(r2.ok) << r2.error;
  EXPECT_FALSE(std::get<Compass>(r2.data).depth_m);
}

TEST(Compass, Malformed) {
  expectReasons({
      {"C82.8P-3.89", "compass_too_few_fields"},
      {"C82.8R-3.89P1T2D3", "compass_order"},
      {"C82.8P--3R1", "compass_number"},
      {"C82.8PR1", "compass_order"},
      {"C82.8P", "compass_syntax"},
      {"C999P0R0", "compass_range"},
  });
  EXPECT_FALSE(parseLine("$C82.8P-3.89R-2.63T20.3D3.2*79", rh(5)).ok);
}

// --- $ACK -----------------------------------------------------------------------------------
TEST(Ack, TypesStatusAndErrors) {
  auto r = parseLine("$ACK,10,1,21*56", rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  const Ack& a = std::get<Ack>(r.data);
  EXPECT_EQ(a.msg_type, 10);
  EXPECT_EQ(a.status, 1);
  EXPECT_EQ(a.err_num, 21);
  EXPECT_STREQ(ackTypeName(a.msg_type), "OMP");
  EXPECT_STREQ(ackErrorName(a.err_num), "OMP: bad values");
  EXPECT_STREQ(ackTypeName(8), "OSD");
  EXPECT_STREQ(ackTypeName(16), "OMW");
  EXPECT_STREQ(ackTypeName(99), "unknown");
  EXPECT_STREQ(ackErrorName(26), "safety rule engaged, command not processed");
  EXPECT_STREQ(ackErrorName(7), "sonar/video control COM or INI configuration");
  auto rw = parseBody("ACK,12,0,0,1,2,3", rh(5));
  ASSERT_TRUE(rw.ok);
  EXPECT_EQ(std::get<Ack>(rw.data).extra.size(), 3u);
}

TEST(Ack, Malformed) {
  expectReasons({
      {"ACK,9,0", "ack_too_few_fields"},
      {"ACK,x,0,0", "ack_msg_type"},
      {"ACK,9,2,0", "ack_status"},
      {"ACK,9,0,-1", "ack_err_num"},
  });
}

// --- $OPI -----------------------------------------------------------------------------------
TEST(Opi, Parses) {
  auto r = parseLine("$OPI,87.0,500.0,-45.0,24.50,-1.80,300,D,0*0E", rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  const Opi& p = std::get<Opi>(r.data);
  EXPECT_DOUBLE_EQ(p.battery_pct, 87.0);
  EXPECT_DOUBLE_EQ(p.capacity_wh, 500.0);
  EXPECT_DOUBLE_EQ(p.power_w, -45.0);
  EXPECT_DOUBLE_EQ(p.voltage_v, 24.5);
  EXPECT_DOUBLE_EQ(p.current_a, -1.8);
  EXPECT_DOUBLE_EQ(p.time_s, 300 * 60.0);
  EXPECT_EQ(p.state, 'D');
  EXPECT_EQ(p.leak, 0);
}

TEST(Opi, Malformed) {
  expectReasons({
      {"OPI,87,500,-45,24.5,-1.8,300,D", "opi_too_few_fields"},
      {"OPI,87,500,-45,24.5,-1.8,300,X,0", "opi_state"},
      {"OPI,87,500,-45,24.5,-1.8,300,D,2", "opi_leak"},
      {"OPI,87,abc,-45,24.5,-1.8,300,D,0", "opi_field_2"},
  });
}

// --- $GPRMC ---------------------------------------------------------------------------------
TEST(Gprmc, ParsesClassicExample) {
  auto r =
      parseLine("$GPRMC,123519.00,A,4807.0380,N,01131.0000,E,022.4,084.4,230394,003.1,W*44", rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  const Gprmc& g = std::get<Gprmc>(r.data);
  EXPECT_TRUE(g.valid);
  EXPECT_DOUBLE_EQ(*g.utc_s, 764426119.0);  // 1994-03-23 12:35:19 UTC (calendar.timegm)
  EXPECT_NEAR(*g.lat_deg, 48.1173, 1e-9);
  EXPECT_NEAR(*g.lon_deg, 11.0 + 31.0 / 60.0, 1e-9);
  EXPECT_NEAR(*g.speed_mps, 22.4 * 1852.0 / 3600.0, 1e-9);
  EXPECT_NEAR(*g.track_rad, 84.4 * kDeg, 1e-12);
  EXPECT_NEAR(*g.magvar_rad, -3.1 * kDeg, 1e-12);
}

TEST(Gprmc, NoFixHasNoPosition) {
  auto r = parseBody("GPRMC,,V,,,,,,,,,", rh(5));
  ASSERT_TRUE(r.ok) << r.error;
  const Gprmc& g = std::get<Gprmc>(r.data);
  EXPECT_FALSE(g.valid);
  EXPECT_FALSE(g.lat_deg);
  EXPECT_FALSE(g.utc_s);
}

TEST(Gprmc, Malformed) {
  expectReasons({
      {"GPRMC,1,A,4807.0", "gprmc_too_few_fields"},
      {"GPRMC,123519,X,4807.038,N,01131.0,E,0,0,230394,,", "gprmc_status"},
      {"GPRMC,123519,A,4807.038,Q,01131.0,E,0,0,230394,,", "gprmc_lat"},
      {"GPRMC,123519,A,4867.038,N,01131.0,E,0,0,230394,,", "gprmc_lat"},
      {"GPRMC,126019,A,4807.038,N,01131.0,E,0,0,230394,,", "gprmc_time"},
      {"GPRMC,123519,A,4807.038,N,01131.0,E,0,0,231394,,", "gprmc_time"},
  });
  // Found by the fuzzer: a huge time field used to overflow an int conversion.
  EXPECT_EQ(parseBody("GPRMC,1235555555555555555555555555555555555555555555519.00,A,4807.0380,N,"
                      "01131.0000,E,022.4,084.4,230394,003.1,W",
                      rh(5))
                .error,
            "gprmc_time");
}

// --- Serializers ----------------------------------------------------------------------------
TEST(Serialize, OsdAsGoby) {
  EXPECT_EQ(serialize(OsdRequest{}, rh(5)), "$OSD,G,C,S,P,,,,*5F");
  auto r = parseLine(serialize(OsdRequest{}, rh(5)), rh(5));
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(std::get<OsdRequest>(r.data).compass);
  EXPECT_FALSE(std::get<OsdRequest>(r.data).dvl);
}

TEST(Serialize, OmsDepthUnitsPerRemoteHelmVersion) {
  OmsCommand c;
  c.heading_rad = 90.0 * kDeg;
  c.depth_m = 5.0;
  c.max_pitch_rad = 20.0 * kDeg;
  c.speed_mps = 2.5 * kKnotToMps;
  c.timeout_s = 5;
  EXPECT_EQ(serialize(c, rh(5)), "$OMS,90.0,5.0,20.0,2.5,5*41");
  // RH 4: feet. 5 m = 16.404 ft.
  const std::string rh4 = serialize(c, rh(4));
  EXPECT_EQ(rh4.substr(0, 19), "$OMS,90.0,16.4,20.0");
  auto back = parseLine(rh4, rh(4));
  ASSERT_TRUE(back.ok);
  EXPECT_NEAR(std::get<OmsCommand>(back.data).depth_m, 16.4 * 0.3048, 1e-9);
}

TEST(Serialize, OmsHeadingWrapsAfterRounding) {
  OmsCommand c;
  c.heading_rad = 359.97 * kDeg;
  EXPECT_EQ(serialize(c, rh(5)).substr(0, 9), "$OMS,0.0,");
  c.heading_rad = -90.0 * kDeg;
  EXPECT_EQ(serialize(c, rh(5)).substr(0, 11), "$OMS,270.0,");
}

TEST(Serialize, OmpFiveHexBytes) {
  OmpCommand c;
  c.fins_raw = {{0xFF, 0x00, 0x80, 0x80}};
  c.motor_raw = 0x80;
  c.timeout_s = 5;
  EXPECT_EQ(serialize(c, rh(5)), "$OMP,FF00808080,00,5*43");
  auto r = parseLine(serialize(OmpCommand{}, rh(5)), rh(5));
  ASSERT_TRUE(r.ok);
  for (auto b : std::get<OmpCommand>(r.data).fins_raw) EXPECT_EQ(b, 128);  // neutral
  EXPECT_EQ(std::get<OmpCommand>(r.data).motor_raw, 128);
  EXPECT_FALSE(parseBody("OMP,FF008080,00,5", rh(5)).ok);
  EXPECT_FALSE(parseBody("OMP,FF00808080,00,121", rh(5)).ok);
}

TEST(Serialize, MissionCommands) {
  const ProtocolOptions o = rh(5);
  EXPECT_EQ(serialize(OjwCommand{3}, o), "$OJW,3*4D");
  OmstartCommand s;
  s.mission_name = "mission1.mis";
  EXPECT_EQ(serialize(s, o), "$OMSTART,0,0,0,0,mission1.mis,*46");
  EXPECT_EQ(serialize(OmstopCommand{}, o), "$OMSTOP,0*06");
  OposCommand p;
  p.lat_deg = 41.5;
  p.lon_deg = -70.25;
  p.speed_mps = 3.0 * kKnotToMps;
  EXPECT_EQ(serialize(p, o), "$OPOS,41.500000,-70.250000,3.0,,*2F");
  OmwCommand w;
  w.clear = true;
  w.lat_deg = 41.5;
  w.lon_deg = -70.25;
  w.depth1_m = 5.0;
  w.max_pitch_rad = 10.0 * kDeg;
  w.speed_mps = 4.0 * kKnotToMps;
  EXPECT_EQ(serialize(w, o), "$OMW,CLEAR,41.500000,-70.250000,5.0,,10.0,4.0,0,*23");
  OmwCommand stop;
  stop.stop = true;
  EXPECT_EQ(serialize(stop, o), "$OMW,STOP*61");
  // Round trips through the simulator-side parsers.
  auto rw = parseLine(serialize(w, o), o);
  ASSERT_TRUE(rw.ok) << rw.error;
  EXPECT_TRUE(std::get<OmwCommand>(rw.data).clear);
  EXPECT_DOUBLE_EQ(std::get<OmwCommand>(rw.data).depth1_m, 5.0);
  EXPECT_TRUE(std::get<OmwCommand>(parseLine("$OMW,STOP*61", o).data).stop);
  EXPECT_EQ(std::get<OjwCommand>(parseLine("$OJW,3*4D", o).data).waypoint, 3);
  EXPECT_FALSE(parseBody("OJW,1000", o).ok);
  EXPECT_EQ(std::get<OmstartCommand>(parseLine(serialize(s, o), o).data).mission_name,
            "mission1.mis");
  EXPECT_FALSE(parseBody("OMSTART,2,0,0,0,m", o).ok);
  EXPECT_FALSE(parseBody("OPOS,95,0,1", o).ok);
}

TEST(Serialize, UvcSideRoundTrips) {
  const ProtocolOptions o = rh(5);
  auto osi = std::get<Osi>(parseLine(kOsiRh5, o).data);
  auto again = parseLine(serialize(osi, o), o);
  ASSERT_TRUE(again.ok) << again.error;
  const Osi& b = std::get<Osi>(again.data);
  EXPECT_EQ(b.mode, osi.mode);
  EXPECT_NEAR(b.depth_m, osi.depth_m, 1e-3);
  EXPECT_NEAR(b.heading_rad, osi.heading_rad, 1e-3);
  EXPECT_NEAR(*b.altitude_m, *osi.altitude_m, 1e-2);
  EXPECT_NEAR(b.lat_deg, osi.lat_deg, 1e-6);

  Compass c;
  c.heading_rad = 82.8 * kDeg;
  c.pitch_rad = -3.89 * kDeg;
  c.roll_rad = -2.63 * kDeg;
  c.temp_c = 20.3;
  c.depth_m = 3.2 * kFootToM;
  EXPECT_EQ(serialize(c, o),
            "$C82.8P-3.89R-2.63T20.3D3.20*" + std::string(serialize(c, o)).substr(29, 2));
  EXPECT_TRUE(parseLine(serialize(c, o), o).ok);

  Gprmc g;
  g.valid = true;
  g.utc_s = 764426119.0;
  g.lat_deg = 48.1173;
  g.lon_deg = -11.5166667;
  g.speed_mps = 1.0;
  auto gr = parseLine(serialize(g, o), o);
  ASSERT_TRUE(gr.ok) << gr.error << " " << serialize(g, o);
  EXPECT_DOUBLE_EQ(*std::get<Gprmc>(gr.data).utc_s, 764426119.0);
  EXPECT_NEAR(*std::get<Gprmc>(gr.data).lon_deg, -11.5166667, 1e-6);

  Ack a{9, 1, 20, {}};
  EXPECT_EQ(std::get<Ack>(parseLine(serialize(a, o), o).data).err_num, 20);
  Opi p;
  p.battery_pct = 50;
  EXPECT_TRUE(parseLine(serialize(p, o), o).ok);
}

TEST(Parse, UnknownAndEmpty) {
  EXPECT_EQ(parseLine("$XYZ,1,2*" + std::string("00"), rh(5)).ok, false);
  EXPECT_EQ(parseLine("$", rh(5)).error, "empty");
  expectReasons({
      {"XYZ,1,2", "unknown_sentence"},
      {"", "empty"},
      {"CLEAR", "unknown_sentence"},
  });
}
