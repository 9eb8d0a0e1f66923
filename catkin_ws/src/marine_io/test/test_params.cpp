// rostest: the parameter helpers of the drivers' glue, above all the renamed keys (a launch file
// written before a rename must keep working, with a warning naming the new key).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <string>

#include "marine_io/ros/params.h"
#include "marine_io/ros/rostest_main.h"

using marine_io::Renamed;

TEST(RenamedParam, NewNameIsRead) {
  ros::NodeHandle p("~new_only");
  p.setParam("cycle_s", 20.0);
  EXPECT_DOUBLE_EQ(marine_io::optionalParam<double>(p, Renamed{"cycle_s", "cycle", {}}, 30.0, "t"),
                   20.0);
}

TEST(RenamedParam, OldNameIsStillReadAndConverted) {
  ros::NodeHandle p("~old_only");
  p.setParam("max_fin_deg", 15.0);
  p.setParam("poll_rate_hz", 10);  // an int in YAML is still a number
  p.setParam("cycle", 30);
  const Renamed fin{"max_fin_rad", "max_fin_deg", marine_io::degreesToRadians};
  EXPECT_NEAR(marine_io::optionalParam<double>(p, fin, 0.0, "t"), 15.0 * M_PI / 180.0, 1e-12);
  const Renamed poll{"poll_period_s", "poll_rate_hz", marine_io::hertzToPeriod};
  EXPECT_NEAR(marine_io::optionalParam<double>(p, poll, 1.0, "t"), 0.1, 1e-12);
  marine_io::ParamReader reader(p, "t");
  EXPECT_DOUBLE_EQ(reader.required<double>(Renamed{"cycle_s", "cycle", {}}), 30.0);
  EXPECT_TRUE(reader.ok()) << reader.error();
  const std::string w = marine_io::renamedWarning(p, fin);
  EXPECT_NE(w.find("old_only/max_fin_deg is deprecated: use"), std::string::npos) << w;
  EXPECT_NE(w.find("old_only/max_fin_rad"), std::string::npos) << w;
}

// An old name can only come from a user's file loaded over the (new-name) defaults: it wins.
TEST(RenamedParam, OldNameWinsOverTheDefaultsNewOne) {
  ros::NodeHandle p("~both");
  p.setParam("transducer_depth_m", 2.0);
  p.setParam("transducer_depth", 5.0);
  const Renamed r{"transducer_depth_m", "transducer_depth", {}};
  EXPECT_DOUBLE_EQ(marine_io::optionalParam<double>(p, r, 1.0, "t"), 5.0);
  EXPECT_NE(marine_io::renamedWarning(p, r).find("overrides"), std::string::npos);
  XmlRpc::XmlRpcValue row;
  row["offset_s"] = 1.0;
  row["offset"] = 2.0;
  double offset = 0.0;
  EXPECT_TRUE(marine_io::xmlRenamedNumber(row, "offset_s", "offset", "slot 0", "t", &offset));
  EXPECT_DOUBLE_EQ(offset, 2.0);
}

TEST(RenamedParam, DefaultWhenNeitherIsSetAndRequiredFailsNamingTheNewKey) {
  ros::NodeHandle p("~neither");
  const Renamed r{"origin/latitude_deg", "origin/latitude", {}};
  EXPECT_DOUBLE_EQ(marine_io::optionalParam<double>(p, r, 41.5, "t"), 41.5);
  marine_io::ParamReader reader(p, "t");
  reader.required<double>(r);
  std::string error;
  EXPECT_FALSE(reader.finish(&error));
  EXPECT_NE(error.find("origin/latitude_deg"), std::string::npos) << error;
  int i = 7;
  EXPECT_FALSE(marine_io::getRenamedParam<int>(p, Renamed{"id_x", "id", {}}, &i, "t"));
  EXPECT_EQ(i, 7);
}

TEST(RenamedParam, ListMembersUnderEitherName) {
  ros::NodeHandle p("~rows");
  XmlRpc::XmlRpcValue row;
  row["offset"] = 5;
  row["duration_s"] = 4.5;
  double offset = 0.0, duration = 0.0, missing = -1.0;
  EXPECT_TRUE(marine_io::xmlRenamedNumber(row, "offset_s", "offset", "slot 0", "t", &offset));
  EXPECT_TRUE(marine_io::xmlRenamedNumber(row, "duration_s", "duration", "slot 0", "t", &duration));
  EXPECT_FALSE(marine_io::xmlRenamedNumber(row, "rate_x", "rate", "slot 0", "t", &missing));
  EXPECT_DOUBLE_EQ(offset, 5.0);
  EXPECT_DOUBLE_EQ(duration, 4.5);
  EXPECT_DOUBLE_EQ(missing, -1.0);
}

// The loader idiom: reads go on after a failure, the first failure is the message, and a check
// names the resolved key.
TEST(ParamReader, KeepsTheFirstFailureAndNamesTheKey) {
  ros::NodeHandle p("~reader");
  p.setParam("baud", 19200);
  p.setParam("rate_s", -1.0);
  marine_io::ParamReader reader(p, "t");
  EXPECT_EQ(reader.required<int>("baud"), 19200);
  EXPECT_EQ(reader.optional<std::string>("transport", "serial"), "serial");
  EXPECT_TRUE(reader.ok());
  const double rate = reader.optional<double>("rate_s", 1.0);
  EXPECT_FALSE(reader.check(rate > 0, "rate_s", "must be > 0"));
  reader.required<std::string>("port");  // a second failure, not the message
  std::string error;
  EXPECT_FALSE(reader.finish(&error));
  EXPECT_NE(error.find("reader/rate_s: must be > 0"), std::string::npos) << error;
  EXPECT_EQ(error.find("port"), std::string::npos) << error;
  EXPECT_NEAR(
      reader.renamed<double>("max_fin_rad", "max_fin_deg", 0.5, marine_io::degreesToRadians), 0.5,
      1e-12);
}

MARINE_IO_ROSTEST_MAIN("test_params")
