// decode_log end to end (runs the built executable) and the JSON renderer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "iver3_interface/protocol/json.h"

using namespace iver3_interface::protocol;

namespace {
std::vector<std::string> run(const std::string& args) {
  std::vector<std::string> lines;
  FILE* p = popen((std::string(DECODE_LOG_BIN) + " " + args + " 2>/dev/null").c_str(), "r");
  if (!p) return lines;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) {
    std::string s(buf);
    if (!s.empty() && s.back() == '\n') s.pop_back();
    lines.push_back(s);
  }
  pclose(p);
  return lines;
}
bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST(DecodeLog, OneObjectPerLineWithIssueFieldNames) {
  auto out = run(TEST_DATA_DIR "/replay_sample.txt");
  ASSERT_EQ(out.size(), 9u);
  const std::string& osi = out[0];
  for (const char* k :
       {"\"ok\":true", "\"sentence\":\"OSI\"", "\"fins_raw\":[128,128,128,128]",
        "\"motor_raw\":128", "\"mode\":\"N\"", "\"next_wp\":3", "\"lat_deg\":41.123456",
        "\"lon_deg\":-70.654321", "\"speed_mps\":1.28611111111111", "\"dist_to_wp_m\":123.4",
        "\"error\":\"N\"", "\"altitude_m\":9.99744", "\"magdec_deg\":-14.5",
        "\"mission\":\"survey1\"", "\"heading_deg\":271.3", "\"depth_m\":3.048",
        "\"t\":1559743387"}) {
    EXPECT_TRUE(has(osi, k)) << k << " in " << osi;
  }
  EXPECT_TRUE(has(out[1], "\"sentence\":\"C\"")) << out[1];
  for (const char* k : {"\"heading_deg\":82.8", "\"pitch_deg\":-3.89", "\"roll_deg\":-2.63",
                        "\"temp_c\":20.3", "\"depth_m\":0.97536", "\"t\":1559743387.02"}) {
    EXPECT_TRUE(has(out[1], k)) << k << " in " << out[1];
  }
  EXPECT_TRUE(has(out[2], "\"msg_type\":8,\"status\":0,\"err_num\":0")) << out[2];
  EXPECT_TRUE(has(out[3], "\"sentence\":\"OPI\""));
  EXPECT_TRUE(has(out[4], "\"sentence\":\"GPRMC\""));
  EXPECT_TRUE(has(out[5], "\"ok\":false") && has(out[5], "checksum_mismatch")) << out[5];
  EXPECT_TRUE(has(out[6], "\"ok\":false") && has(out[6], "\"error\":")) << out[6];
  EXPECT_TRUE(has(out[7], "osi_too_few_fields")) << out[7];
  EXPECT_TRUE(has(out[8], "\"err_num\":20")) << out[8];
}

TEST(DecodeLog, SkipsBlankAndCommentLinesAndReportsBadStamps) {
  const std::string path = "/tmp/iver3_decode_log_test_" + std::to_string(getpid()) + ".txt";
  {
    std::ofstream f(path);
    f << "# recorded on the bench\n\n1559743387.03 $ACK,8,0,0*5D\n12x3 $ACK,8,0,0*5D\n"
         "$ACK,8,0,0*5D\n";
  }
  auto out = run(path);
  std::remove(path.c_str());
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(has(out[0], "\"ok\":true") && has(out[0], "\"t\":1559743387.03")) << out[0];
  EXPECT_EQ(out[1], "{\"ok\":false,\"error\":\"bad_timestamp\"}");
  EXPECT_TRUE(has(out[2], "\"ok\":true") && !has(out[2], "\"t\":")) << out[2];
}

TEST(DecodeLog, RemoteHelmVersionSwitchesField16) {
  auto rh5 = run(TEST_DATA_DIR "/replay_sample.txt");
  auto rh4 = run("--remote-helm 4 " TEST_DATA_DIR "/replay_sample.txt");
  ASSERT_FALSE(rh5.empty());
  ASSERT_FALSE(rh4.empty());
  EXPECT_TRUE(has(rh5[0], "\"battery_pct\":87"));
  EXPECT_TRUE(has(rh4[0], "\"battery_pct\":null"));
  EXPECT_TRUE(has(rh4[0], "\"srp_active\":\"87\""));
}

TEST(DecodeLog, UvcLogMode) {
  auto out = run("--uvc-log " TEST_DATA_DIR "/uvc47_sample.log");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(has(out[0], "\"depth_m\":3.25"));
  EXPECT_TRUE(has(out[0], "\"sentence\":\"UVCLOG\""));
}

TEST(DecodeLog, BadArgumentsAndMissingFile) {
  EXPECT_TRUE(run("/nonexistent/file").empty());
  EXPECT_NE(system((std::string(DECODE_LOG_BIN) + " >/dev/null 2>&1").c_str()), 0);
}

// The JSON writer itself is marine_io's (marine_io/test/test_json.cpp).
TEST(Json, FailedParse) {
  ParseResult bad;
  bad.error = "why";
  EXPECT_EQ(toJson(bad, std::nullopt), "{\"ok\":false,\"error\":\"why\"}");
}
