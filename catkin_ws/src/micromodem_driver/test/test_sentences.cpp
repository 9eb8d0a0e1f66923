#include <gtest/gtest.h>

#include "micromodem_driver/protocol/sentences.h"
#include "test_util.h"

using namespace micromodem_driver::protocol;
using mmtest::corruptCs;
using mmtest::withCs;

namespace {

// 2026-12-12 12:00:01 UTC, computed independently with Python's datetime.
constexpr double kT0 = 1797076801.0;

Sentence mustParse(const std::string& line) {
  Sentence s;
  std::string err;
  EXPECT_TRUE(parseLine(line, &s, &err)) << line << ": " << err;
  return s;
}

bool fails(const std::string& line) {
  Sentence s;
  std::string err;
  const bool ok = parseLine(line, &s, &err);
  if (!ok) {
    EXPECT_FALSE(err.empty());
  }
  return !ok;
}

// goby's v4-style CACST example (protocols.md B.4): mode 0, TOA 223413.0000, clock mode 0,
// doppler -1.2, noise 45, carrier 10000, bandwidth 2000.
const char* kCstV4 =
    "$CACST,0,223413.0000,0,1234,30,500,140,250,0,0,100,0,0,1,2,0,1,1,0,180,10.5,12.3,0.0,-15.2,"
    "200,-1.2,45,10000,2000";
const char* kCstV6 =
    "$CACST,6,0,20261212120006.123456,3,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,190,15.5,"
    "14.2,0.0,-20.1,0,0.5,40,25000,5000";
const char* kCstV8 =
    "$CACST,8,0,20261212120006.123456,14,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,190,15.5,"
    "14.2,0.0,-20.1,0,-0.3,40,25000,5000,77,1,1,0";
const char* kXstV6 = "$CAXST,6,20261212,120006.000000,3,0,200,4000,25000,1,1,0,0,1,1,3,64";
const char* kXstV0 = "$CAXST,20261212,120006.0000,3,0,200,4000,25000,1,1,0,0,1,1,3,64";

}  // namespace

// Every modelled sentence: good, bad checksum, truncated, wrong field count, out of range.
struct Case {
  const char* good;
  const char* wrong_count;
  const char* out_of_range;
};

class SentenceCases : public ::testing::TestWithParam<Case> {};

TEST_P(SentenceCases, GoodBadTruncatedCountRange) {
  const Case c = GetParam();
  const std::string good = withCs(c.good);
  Sentence s = mustParse(good);
  EXPECT_FALSE(std::holds_alternative<Unknown>(s)) << good;
  // Serializing the typed value and parsing it again gives the same identifier and bytes.
  const std::string again = serialize(s);
  Sentence s2 = mustParse(again);
  EXPECT_EQ(sentenceId(s), sentenceId(s2));
  EXPECT_EQ(again, serialize(s2));
  EXPECT_TRUE(fails(corruptCs(good))) << "bad checksum accepted: " << good;
  EXPECT_TRUE(fails(good.substr(0, good.size() / 2))) << "truncated accepted: " << good;
  EXPECT_TRUE(fails(good.substr(0, good.size() - 3))) << "checksum-less accepted: " << good;
  EXPECT_TRUE(fails(withCs(c.wrong_count))) << "wrong count accepted: " << c.wrong_count;
  EXPECT_TRUE(fails(withCs(c.out_of_range))) << "out of range accepted: " << c.out_of_range;
}

INSTANTIATE_TEST_SUITE_P(
    AllSentences, SentenceCases,
    ::testing::Values(
        Case{"$CCCFG,SRC,1", "$CCCFG,SRC", "$CCCFG,,1"},
        Case{"$CACFG,SNV,1", "$CACFG,SNV,1,2", "$CACFG,,1"},
        Case{"$CCCFQ,ALL", "$CCCFQ,ALL,1", "$CCCFQ,"},
        Case{"$CCCLK,2026,12,12,12,0,1", "$CCCLK,2026,12,12,12,0", "$CCCLK,2026,13,12,12,0,1"},
        Case{"$CACLK,2024,2,29,23,59,59", "$CACLK,2024,2,29,23,59,59,0",
             "$CACLK,2026,2,29,23,59,59"},
        Case{"$CCTMS,2026-12-12T12:00:01Z,0", "$CCTMS,2026-12-12T12:00:01Z",
             "$CCTMS,2026-12-32T12:00:01Z,0"},
        Case{"$CATMS,0,2026-12-12T12:00:01Z", "$CATMS,0", "$CATMS,5,2026-12-12T12:00:01Z"},
        Case{"$CCTMQ,0", "$CCTMQ,0,0", "$CCTMQ,10"},
        Case{"$CATMQ,2026-12-12T12:00:01Z,RTC,EXT", "$CATMQ,2026-12-12T12:00:01Z,RTC",
             "$CATMQ,2026-12-12T25:00:01Z,RTC,EXT"},
        Case{"$CCCYC,0,1,0,1,0,1", "$CCCYC,0,1,0,1,0", "$CCCYC,0,1,0,9,0,1"},
        Case{"$CACYC,0,1,0,1,0,1", "$CACYC,0,1,0,1,0,1,1", "$CACYC,0,200,0,1,0,1"},
        Case{"$CADRQ,120005,1,0,0,64,1", "$CADRQ,120005,1,0,0,64", "$CADRQ,250005,1,0,0,64,1"},
        Case{"$CCTXD,1,0,0,CA01", "$CCTXD,1,0,0", "$CCTXD,1,0,2,CA01"},
        Case{"$CATXD,1,0,0,CA01", "$CATXD,1,0,0,CA01,1", "$CATXD,1,0,0,CA0"},
        Case{"$CARXD,1,0,0,1,CA01", "$CARXD,1,0,0,CA01", "$CARXD,1,0,0,9,CA01"},
        Case{"$CAACK,1,2,1", "$CAACK,1,2", "$CAACK,1,2,1,7"},
        Case{"$CAMSG,BAD_CRC,0", "$CAMSG,BAD_CRC,0,1", "$CAMSG,,0"},
        Case{"$CAERR,120005,CYC,2,bad", "$CAERR,120005", "$CAERR,990005,CYC,2,bad"},
        Case{"$CAREV,120005,AUV,2.0.26038", "$CAREV,120005,AUV", "$CAREV,126105,AUV,2.0"},
        Case{kCstV4,
             "$CACST,0,223413.0000,0,1234,30,500,140,250,0,0,100,0,0,1,2,0,1,1,0,180,10.5,12.3,0.0,"
             "-15.2,200,-1.2,45,10000",
             "$CACST,0,223413.0000,0,1234,30,500,140,250,0,0,100,0,0,1,2,0,1,1,0,180,10.5,12.3,0.0,"
             "-15.2,200,-99.0,45,10000,2000"},
        Case{kCstV6,
             "$CACST,6,0,20261212120006.123456,3,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,190,"
             "15.5,14.2,0.0,-20.1,0,0.5,40,25000",
             "$CACST,6,0,20261312120006.123456,3,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,190,"
             "15.5,14.2,0.0,-20.1,0,0.5,40,25000,5000"},
        Case{kCstV8,
             "$CACST,8,0,20261212120006.123456,14,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,"
             "190,15.5,14.2,0.0,-20.1,0,-0.3,40,25000,5000,77,1,1",
             "$CACST,8,0,20261212120006.123456,14,1500,25,600,150,250,-2,-1,10,4,1,300,0,0,3,1,0,"
             "190,15.5,14.2,0.0,-20.1,0,-0.3,40,25000,5000,77,1,1,0"},
        Case{kXstV6, "$CAXST,6,20261212,120006.000000,3,0,200,4000,25000,1,1,0,0,1,1,3",
             "$CAXST,6,20261212,120006.000000,40,0,200,4000,25000,1,1,0,0,1,1,3,64"},
        Case{kXstV0, "$CAXST,20261212,120006.0000,3,0,200,4000,25000,1,1,0,0,1,1,3,64,1",
             "$CAXST,20261212,120006.0000,3,0,200,4000,25000,1,1,0,2,1,1,3,64"},
        Case{"$CATOA,120005.5000,3", "$CATOA,120005.5000", "$CATOA,120005.5000,99"},
        Case{"$CADOP,0.5", "$CADOP", "$CADOP,99.0"}, Case{"$CCMPC,1,2", "$CCMPC,1", "$CCMPC,1,200"},
        Case{"$CAMPC,1,2", "$CAMPC,1,2,3", "$CAMPC,-1,2"},
        Case{"$CAMPA,1,2", "$CAMPA,1", "$CAMPA,1,128"},
        Case{"$CAMPR,2,1,0.6667", "$CAMPR,2,1", "$CAMPR,2,1,500"},
        Case{"$CCPDT,1,1,0,0,3000,1,1,0,0", "$CCPDT,1,1,0,0,3000,1,1,0",
             "$CCPDT,1,5,0,0,3000,1,1,0,0"},
        Case{"$SNTTA,0.5,,1.25,,120005.25", "$SNTTA,0.5,,1.25,", "$SNTTA,0.5,,1.25,,120075.25"}));

TEST(Sentences, CstV4GobyExampleFields) {
  const Sentence s = mustParse(withCs(kCstV4));
  const Cst& c = std::get<Cst>(s);
  EXPECT_EQ(4, c.version_number);
  EXPECT_EQ(0, c.mode);
  EXPECT_FALSE(c.toa_has_date);
  EXPECT_DOUBLE_EQ(22 * 3600 + 34 * 60 + 13, c.toa);
  EXPECT_EQ(0, c.toa_mode);
  EXPECT_EQ(1234, c.mfd_peak);
  EXPECT_EQ(0, c.rate_num);
  EXPECT_EQ(1, c.src);
  EXPECT_EQ(2, c.dest);
  EXPECT_TRUE(c.dop_valid);
  EXPECT_DOUBLE_EQ(-1.2, c.dop);
  EXPECT_EQ(45, c.noise);
  EXPECT_EQ(10000, c.carrier);
  EXPECT_EQ(2000, c.bandwidth);
  EXPECT_EQ(-1, c.sequence_number);
}

TEST(Sentences, CstV6AndV8ShiftFields) {
  const Cst c6 = std::get<Cst>(mustParse(withCs(kCstV6)));
  EXPECT_EQ(6, c6.version_number);
  EXPECT_TRUE(c6.toa_has_date);
  EXPECT_NEAR(1797076806.123456, c6.toa, 1e-6);
  EXPECT_EQ(3, c6.toa_mode);
  EXPECT_EQ(-2, c6.shift_ain);
  EXPECT_EQ(-1, c6.shift_ainp);
  EXPECT_EQ(1, c6.src);
  EXPECT_EQ(0, c6.dest);
  EXPECT_DOUBLE_EQ(15.5, c6.snr_in);
  EXPECT_DOUBLE_EQ(-20.1, c6.mse);
  EXPECT_DOUBLE_EQ(0.5, c6.dop);
  EXPECT_EQ(5000, c6.bandwidth);
  const Cst c8 = std::get<Cst>(mustParse(withCs(kCstV8)));
  EXPECT_EQ(8, c8.version_number);
  EXPECT_EQ(14, c8.toa_mode);
  EXPECT_DOUBLE_EQ(-0.3, c8.dop);
  EXPECT_EQ(77, c8.sequence_number);
  EXPECT_EQ(1, c8.data_rate);
  EXPECT_EQ(1, c8.num_data_frames);
  EXPECT_EQ(0, c8.num_bad_data_frames);
  // v7 is parsed like v6 (pyacomms does the same; protocols.md B.4).
  std::string v7 = kCstV6;
  v7[7] = '7';
  EXPECT_EQ(7, std::get<Cst>(mustParse(withCs(v7))).version_number);
}

TEST(Sentences, CstEmptyDopplerAndPacketTimeout) {
  const std::string no_dop =
      "$CACST,6,0,20261212120006.123456,3,1500,25,600,150,250,-2,-1,10,4,1,1,0,0,3,1,0,190,15.5,"
      "14.2,0.0,-20.1,0,,40,25000,5000";
  EXPECT_FALSE(std::get<Cst>(mustParse(withCs(no_dop))).dop_valid);
  const std::string timeout = "$CACST,6,2,20261212120006.123456,3" + std::string(26, ',');
  const Cst t = std::get<Cst>(mustParse(withCs(timeout)));
  EXPECT_EQ(2, t.mode);
}

TEST(Sentences, XstV6AndV0Time) {
  const Xst x6 = std::get<Xst>(mustParse(withCs(kXstV6)));
  EXPECT_EQ(6, x6.version_number);
  EXPECT_DOUBLE_EQ(kT0 + 5.0, x6.time);
  EXPECT_EQ(3, x6.toa_mode);
  EXPECT_EQ(1, x6.src);
  EXPECT_EQ(64, x6.nbytes);
  EXPECT_EQ(-1, x6.actual_carrier);
  const Xst x0 = std::get<Xst>(mustParse(withCs(kXstV0)));
  EXPECT_EQ(0, x0.version_number);
  EXPECT_DOUBLE_EQ(kT0 + 5.0, x0.time);
  const std::string v7 =
      "$CAXST,7,20261212,120006.250000,3,0,200,4000,25000,1,1,0,0,1,1,3,64,25010";
  const Xst x7 = std::get<Xst>(mustParse(withCs(v7)));
  EXPECT_DOUBLE_EQ(kT0 + 5.25, x7.time);
  EXPECT_EQ(25010, x7.actual_carrier);
}

TEST(Sentences, ClockAndTimeSentences) {
  EXPECT_DOUBLE_EQ(kT0, std::get<Clk>(mustParse(withCs("$CCCLK,2026,12,12,12,0,1"))).time);
  EXPECT_DOUBLE_EQ(1709251199.0,
                   std::get<Clk>(mustParse(withCs("$CACLK,2024,2,29,23,59,59"))).time);
  EXPECT_DOUBLE_EQ(kT0, std::get<Tms>(mustParse(withCs("$CCTMS,2026-12-12T12:00:01Z,0"))).time);
  // Exact wire text, checksums computed independently (Python reduce-xor).
  EXPECT_EQ("$CCCLK,2026,12,12,12,0,1*40", serialize(Clk{false, kT0}));
  EXPECT_EQ("$CCTMS,2026-12-12T12:00:01Z,0*70", serialize(Tms{kT0, 0}));
  EXPECT_EQ("$CCCYC,0,1,0,1,0,1*58", serialize(Cyc{false, 0, 1, 0, 1, 0, 1}));
  EXPECT_EQ("$CCTXD,1,0,0,CA01*7A", serialize(Txd{false, 1, 0, 0, {0xCA, 0x01}}));
  EXPECT_EQ("$CCCFG,SNV,1*38", serialize(Cfg{false, "SNV", "1"}));
  EXPECT_EQ("$CCMPC,2,1*5D", serialize(Mpc{Mpc::Kind::kCommand, 2, 1}));
}

TEST(Sentences, RangingSentences) {
  const Mpr m = std::get<Mpr>(mustParse(withCs("$CAMPR,2,1,-0.6667")));
  EXPECT_EQ(2, m.src);
  EXPECT_DOUBLE_EQ(0.6667, m.owtt);
  const Tta t = std::get<Tta>(mustParse(withCs("$SNTTA,0.5,,1.25,,120005.25")));
  EXPECT_TRUE(t.valid[0]);
  EXPECT_FALSE(t.valid[1]);
  EXPECT_DOUBLE_EQ(1.25, t.travel_time[2]);
  EXPECT_DOUBLE_EQ(12 * 3600 + 5.25, t.time_sod);
  const Pdt p = std::get<Pdt>(mustParse(withCs("$CCPDT,1,1,0,0,3000,1,1,0,0")));
  EXPECT_EQ(3000, p.timeout_ms);
  EXPECT_EQ(1, p.enable[1]);
}

TEST(Sentences, UnknownPassesThroughRaw) {
  const std::string gps = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A";
  const Sentence s = mustParse(gps);
  ASSERT_TRUE(std::holds_alternative<Unknown>(s));
  EXPECT_EQ("GPRMC", sentenceId(s));
  EXPECT_EQ(gps, serialize(s));
}

// Parse failures carry a stable reason (what the engine counts and decode_log prints) and a
// human-readable detail naming the identifier (CONTRIBUTING.md, errors).
TEST(Sentences, FailuresHaveStableReasons) {
  auto reason = [](const std::string& line, std::string* detail = nullptr) {
    Sentence s;
    std::string err;
    EXPECT_FALSE(parseLine(withCs(line), &s, &err, true, detail)) << line;
    return err;
  };
  std::string detail;
  EXPECT_EQ("field_count", reason("$CCCLK,2026,12,12,12,0", &detail));
  EXPECT_EQ(0u, detail.rfind("CCCLK: wrong field count", 0)) << detail;
  EXPECT_EQ("out_of_range", reason("$CCCLK,2026,13,12,12,0,1"));
  EXPECT_EQ("bad_time", reason("$CACLK,2026,2,29,23,59,59"));  // not a leap year
  EXPECT_EQ("bad_integer", reason("$CCCLK,2026,x,12,12,0,1"));
  EXPECT_EQ("empty_field", reason("$CCCFQ,"));
  EXPECT_EQ("checksum_mismatch", [] {
    Sentence s;
    std::string err;
    EXPECT_FALSE(parseLine(corruptCs(withCs("$CCCFQ,SRC")), &s, &err));
    return err;
  }());
  EXPECT_STREQ("unsupported_version", sentenceErrorName(SentenceError::kUnsupportedVersion));
  NmeaSentence n;
  ASSERT_EQ(marine_io::FrameError::kOk, parseNmea(withCs("$CCCLK,2026,12,12,12,0"), &n));
  Sentence s;
  EXPECT_EQ(SentenceError::kFieldCount, parseSentence(n, &s));  // detail is optional
}
