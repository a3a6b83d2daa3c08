// End-to-end tests of `tetrabot export`: bad input (one line, exit 2,
// nothing written) and the files of each target.
#include "cli_fixture.h"

namespace tetrabot_cli_test {
namespace {

class ExportCliTest : public CliTest {};

TEST_F(ExportCliTest, BadInputIsRefusedAndNothingIsWritten) {
  ExpectRefused({"export", "demo", "--target", "rust", "--out", "fw"},
                {"--target", "'rust'", "c, arduino-dynamixel, csv"});
  for (const std::string rate : {"0", "-1", "1001", "nan"}) {
    ExpectRefused({"export", "demo", "--target", "c", "--out", "fw", "--rate=" + rate}, {"--rate"});
  }
  ExpectRefused({"export", "demo", "--target", "c", "--out", "fw", "--rate", "1001"},
                {"--rate: 1001 is out of range, allowed (0, 1000] Hz"});
  ExpectRefused({"export", "demo", "--target", "csv", "--out", "fw", "--rate", "5"},
                {"--rate", "fewer than 8 times a period"});
  ExpectRefused({"export", "demo", "--target", "c", "--out", "fw", "--duration", "2"},
                {"--duration", "--target csv"});
  ExpectRefused({"export", "demo", "--target", "csv", "--out", "fw", "--duration", "0"},
                {"--duration", "(0, 3600] s"});
  ExpectRefused(
      {"export", "demo", "--target", "arduino-dynamixel", "--out", "fw", "--sketch", "my gait"},
      {"--sketch", "'my gait'"});
  ExpectRefused({"export", "no-such-gait", "--target", "c", "--out", "fw"}, {"no-such-gait"});
  ExpectRefused({"export", "demo", "--target", "c", "--out", "fw", "--engine", "bullet"},
                {"--engine", "bullet"});
  ExpectRefused({"export", "demo", "--target", "c", "--out", "fw", "--permute", "0,0,1,2"},
                {"--permute"});
  // a directory whose parent is missing is not made, nor is a file overwritten
  ExpectRefused({"export", "demo", "--target", "c", "--out", "missing/fw"}, {"--out", "missing"});
  Write("file", "not a directory\n");
  ExpectRefused({"export", "demo", "--target", "c", "--out", "file"}, {"--out", "not a directory"});
  EXPECT_EQ(ReadFile(dir_ / "file"), "not a directory\n");
}

// Only the arduino-dynamixel target has a sketch to name: --sketch with c or
// csv is refused, not ignored.
TEST_F(ExportCliTest, SketchIsOnlyForTheArduinoTarget) {
  for (const std::string target : {"c", "csv"}) {
    ExpectRefused({"export", "demo", "--target", target, "--out", "fw", "--sketch", "walker"},
                  {"--sketch", "--target arduino-dynamixel"});
  }
  const RunResult r = Run({"export", "demo", "--target", "arduino-dynamixel", "--out", "fw",
                           "--sketch", "walker", "--engine", "native"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_TRUE(fs::exists(dir_ / "fw/walker/walker.ino"));
  EXPECT_FALSE(fs::exists(dir_ / "fw/tetrabot"));
}

// A trailing separator on --out names the same directory ("o3/" is o3).
TEST_F(ExportCliTest, OutMayEndInASlash) {
  RunResult r = Run({"export", "demo", "--target", "c", "--out", "o3/", "--engine", "native"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "o3/tetrabot_gait.h"));
  EXPECT_TRUE(fs::exists(dir_ / "o3/tetrabot_gait.c"));
  // an existing one, with two
  r = Run({"export", "demo", "--target", "csv", "--out", "o3//", "--duration", "1"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_TRUE(fs::exists(dir_ / "o3/setpoints.csv"));
  // and a missing parent is still refused, named without the slash
  ExpectRefused({"export", "demo", "--target", "c", "--out", "missing/o4/"},
                {"--out", "directory missing does not exist"});
}

// A file where the sketch's folder goes, or a directory where a file goes:
// refused before simulating (exit 2, one line naming the path), nothing
// written, not found only when writing (exit 4).
TEST_F(ExportCliTest, AnOutputThatCannotBeWrittenIsRefusedUpFront) {
  fs::create_directory(dir_ / "fw");
  Write("fw/tetrabot", "a file\n");
  ExpectRefused({"export", "demo", "--target", "arduino-dynamixel", "--out", "fw"},
                {"--out", "fw/tetrabot", "not a directory"});
  EXPECT_EQ(ReadFile(dir_ / "fw/tetrabot"), "a file\n");
  fs::create_directories(dir_ / "c/tetrabot_gait.c");
  ExpectRefused({"export", "demo", "--target", "c", "--out", "c/"},
                {"--out", "c/tetrabot_gait.c", "is a directory"});
  fs::create_directories(dir_ / "s/walker/walker.ino");
  ExpectRefused(
      {"export", "demo", "--target", "arduino-dynamixel", "--out", "s", "--sketch", "walker"},
      {"--out", "s/walker/walker.ino", "is a directory"});
  // a dangling symbolic link is there too (fs::exists follows it to nothing)
  fs::create_symlink("nowhere", dir_ / "e4");
  ExpectRefused({"export", "demo", "--target", "c", "--out", "e4"},
                {"--out", "e4", "not a directory"});
  // nothing beside what was there
  std::set<std::string> written;
  for (const auto& e : fs::recursive_directory_iterator(dir_)) {
    written.insert(fs::relative(e.path(), dir_).string());
  }
  EXPECT_EQ(written, (std::set<std::string>{"fw", "fw/tetrabot", "c", "c/tetrabot_gait.c", "s",
                                            "s/walker", "s/walker/walker.ino", "e4"}));
}

TEST_F(ExportCliTest, WritesEachTargetIntoTheDirectory) {
  RunResult r = Run({"export", "demo", "--target", "c", "--out", "fw", "--engine", "native"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  const std::string h = ReadFile(dir_ / "fw/tetrabot_gait.h");
  EXPECT_NE(h.find("#define TETRABOT_GAIT_ENGINE \"native\""), std::string::npos);
  EXPECT_NE(h.find("#define TETRABOT_GAIT_RATE_HZ 100.0"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "fw/tetrabot_gait.c"));
  EXPECT_NE(r.out.find("fw/tetrabot_gait.h"), std::string::npos) << r.out;

  // the sketch into the same directory: its C is the C target's
  r = Run({"export", "demo", "--target", "arduino-dynamixel", "--out", "fw", "--engine", "native"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_TRUE(fs::exists(dir_ / "fw/tetrabot/tetrabot.ino"));
  EXPECT_EQ(ReadFile(dir_ / "fw/tetrabot/tetrabot_gait.h"), h);
  EXPECT_EQ(ReadFile(dir_ / "fw/tetrabot/tetrabot_gait.c"), ReadFile(dir_ / "fw/tetrabot_gait.c"));

  r = Run({"export", "demo", "--target", "csv", "--out", "csv", "--rate", "50", "--duration", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string csv = ReadFile(dir_ / "csv/setpoints.csv");
  EXPECT_EQ(CountLines(csv), 1 + 101);  // the header, 0 to 2 s at 50 Hz
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,motor0_setpoint,motor1_setpoint,motor2_setpoint,motor3_setpoint");
}

}  // namespace
}  // namespace tetrabot_cli_test
