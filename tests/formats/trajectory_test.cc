// The trajectory's channel table (formats/trajectory.h): each channel's
// width, its CSV columns and the CSV they make.
#include "tetrabot/formats/trajectory.h"

#include <gtest/gtest.h>

#include <set>

#include "tetrabot/io/number.h"

namespace tetrabot::formats {
namespace {

TEST(TrajectoryChannels, EveryChannelHasItsWidthOfColumnsOrNone) {
  std::set<std::string> names, columns;
  for (const Channel& c : TrajectoryChannels()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_GE(c.width, 1) << c.name;
    EXPECT_LE(c.width, model::kMotors) << c.name;
    EXPECT_TRUE(c.columns.empty() || static_cast<int>(c.columns.size()) == c.width) << c.name;
    for (const std::string& col : c.columns) EXPECT_TRUE(columns.insert(col).second) << col;
    EXPECT_FALSE(c.meaning.empty()) << c.name;
    EXPECT_TRUE(c.get) << c.name;
  }
  EXPECT_EQ(TrajectoryChannels().front().name, "t");
}

TEST(TrajectoryChannels, TheCsvRowIsTheChannelsValues) {
  Sample s{};
  s.t = 0.25;
  s.frame.position = {1.5, -2.0, 0.125};
  s.sphere.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  s.motor_angle = {0.1, 0.2, 0.3, 0.4};
  s.spring_force = {1, 2, 3, 4};
  s.motor_torque = {9, 9, 9, 9};  // not in the CSV
  s.frame_contacts = 3;
  const std::string csv = TrajectoryCsv({s});
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_TRUE(header.starts_with("t,frame_x,frame_y,frame_z,frame_qw,")) << header;
  EXPECT_TRUE(header.ends_with(",spring3_force,frame_contacts,sphere_contacts")) << header;
  std::string row;
  double values[model::kMotors];
  for (const Channel& c : TrajectoryChannels()) {
    if (c.columns.empty()) continue;
    c.get(s, values);
    for (int i = 0; i < c.width; ++i) {
      row += (row.empty() ? "" : ",") + io::Shortest(values[i]);
    }
  }
  EXPECT_EQ(csv.substr(header.size() + 1), row + "\n");
  EXPECT_TRUE(row.ends_with(",3,0")) << "the contacts as integers: " << row;
  EXPECT_EQ(row.find('9'), std::string::npos) << row;
}

}  // namespace
}  // namespace tetrabot::formats
