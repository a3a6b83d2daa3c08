// Tests src/firmware/export.cc: the exported C compiled by the host's C
// compiler (C99, -pedantic, linked against nothing of the project) gives the
// simulator's commanded set points for 60 s to 1e-12 rad; the header's
// provenance; the sketch carries the C byte for byte; the CSV; bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../input_error.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/firmware/export.h"
#include "tetrabot/io/hash.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/version.h"

#ifndef TETRABOT_HOST_CC
#error "TETRABOT_HOST_CC must name the host's C compiler"
#endif
#ifndef TETRABOT_NM
#error "TETRABOT_NM must name nm"
#endif

namespace tetrabot::firmware {
namespace {

namespace fs = std::filesystem;
using tetrabot::testing::ErrorOf;

constexpr double kRate = 100.0;                           // Hz
constexpr control::Permutation kPermutation{2, 0, 3, 1};  // not the identity

const model::Model& DefaultModel() {
  static const model::Model m = model::Compile(model::ResolveRobotSpec("default"), "default");
  return m;
}

// demo's 2 sines per motor, permuted, with channel 1's offset raised so that
// motor 3 (driven by channel 1) runs into the servo's upper limit: the clamp
// is exercised too
control::Controller Gait() {
  control::Controller c = control::ResolveController("demo");
  EXPECT_EQ(c.sines_per_motor, 2);
  c.permutation = kPermutation;
  c.genome[control::GeneIndex(2, 1, 0, control::kOffset)] = 2.2;
  return c;
}

ExportOptions Options(Target target) {
  ExportOptions o;
  o.target = target;
  o.rate = kRate;
  return o;
}

struct TempDir {
  fs::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("tetrabot-firmware-" + std::to_string(getpid()) + "-" + info->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

// Runs a shell command; its exit status (0 on success) and output into `out`.
int Shell(const std::string& command, std::string* out = nullptr) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::string text;
  char buf[65536];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, got);
  const int status = pclose(p);
  if (out) *out = text;
  return status;
}

// the driver: k, then each motor's clamped and raw set point, for 60 s
constexpr const char* kDriver = R"(#include <stdio.h>

#include "tetrabot_gait.h"

int main(void) {
    unsigned long k;
    int i;
    double x[TETRABOT_GAIT_MOTORS];
    for (k = 0; k <= 6000UL; ++k) {
        const double t = (double)k / TETRABOT_GAIT_RATE_HZ;
        tetrabot_gait_set_points(k, x);
        printf("%lu", k);
        for (i = 0; i < TETRABOT_GAIT_MOTORS; ++i) {
            printf(" %.17g %.17g", x[i], tetrabot_gait_raw_set_point(i, t));
        }
        printf("\n");
    }
    return 0;
}
)";

constexpr const char* kCFlags = " -std=c99 -Wall -Wextra -Werror -pedantic -O2";

TEST(FirmwareExport, CMatchesTheSimulatorsCommandedSetPointsFor60s) {
  const control::Controller c = Gait();
  const Files files = Export(DefaultModel(), c, Options(Target::kC));
  ASSERT_EQ(files.size(), 2u);
  ASSERT_TRUE(files.count("tetrabot_gait.h") && files.count("tetrabot_gait.c"));

  TempDir dir;
  for (const auto& [name, bytes] : files) WriteFile(dir.path / name, bytes);
  WriteFile(dir.path / "driver.c", kDriver);
  const std::string cc = std::string(TETRABOT_HOST_CC) + kCFlags;
  const std::string d = dir.path.string();
  std::string log;
  // the gait alone, then linked with the driver against libm only
  ASSERT_EQ(Shell(cc + " -c " + d + "/tetrabot_gait.c -o " + d + "/tetrabot_gait.o", &log), 0)
      << log;
  ASSERT_EQ(
      Shell(cc + " -I" + d + " " + d + "/driver.c " + d + "/tetrabot_gait.o -o " + d + "/gait -lm",
            &log),
      0)
      << log;
  // nothing from outside but sin
  ASSERT_EQ(Shell(std::string(TETRABOT_NM) + " -u " + d + "/tetrabot_gait.o", &log), 0) << log;
  std::set<std::string> undefined;
  {
    std::istringstream in(log);
    std::string kind, name;
    while (in >> kind >> name) undefined.insert(name);
  }
  EXPECT_EQ(undefined, std::set<std::string>{"sin"}) << log;

  std::string printed;
  ASSERT_EQ(Shell(d + "/gait", &printed), 0) << printed;

  // the simulator: 60 s, a sample every 10 steps of 1 ms, so at k / 100 s;
  // the frame held (the set points do not depend on the physics, and a 60 s
  // episode of a raised offset need not stay healthy)
  sim::EpisodeSettings settings;
  settings.duration = 60.0;
  settings.frame_fixed = true;
  const double dt = DefaultModel().spec.simulation.dt;
  settings.record_stride = static_cast<int>(std::lround(1.0 / (kRate * dt)));
  ASSERT_NEAR(settings.record_stride * dt, 1.0 / kRate, 1e-15);
  std::vector<sim::Sample> samples;
  const sim::EpisodeResult r = sim::RunEpisode(DefaultModel(), c, settings, &samples);
  ASSERT_TRUE(r.healthy()) << r.reason;
  ASSERT_EQ(samples.size(), 6001u);

  const model::ActuatorSpec& a = DefaultModel().spec.actuator;
  std::istringstream in(printed);
  double worst = 0.0, worst_raw = 0.0;
  int clamped = 0;
  for (unsigned long k = 0; k <= 6000; ++k) {
    unsigned long printed_k = 0;
    ASSERT_TRUE(in >> printed_k) << "row " << k;
    ASSERT_EQ(printed_k, k);
    const sim::Sample& s = samples[k];
    ASSERT_NEAR(s.t, static_cast<double>(k) / kRate, 1e-12);
    for (int i = 0; i < model::kMotors; ++i) {
      std::string x_text, raw_text;
      ASSERT_TRUE(in >> x_text >> raw_text);
      const double x = std::strtod(x_text.c_str(), nullptr);
      const double raw = std::strtod(raw_text.c_str(), nullptr);
      // what the servo is commanded: the recorded set point, clamped
      const double commanded = std::clamp(s.motor_setpoint[i], a.angle_min, a.angle_max);
      if (commanded != s.motor_setpoint[i]) ++clamped;
      worst = std::max(worst, std::fabs(x - commanded));
      worst_raw = std::max(worst_raw, std::fabs(raw - s.motor_setpoint[i]));
    }
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(worst_raw, 1e-12);
  EXPECT_GT(clamped, 100) << "the clamp was not exercised";
  std::printf(
      "[ measured ] 6001 instants x 4 motors, %d clamped: largest difference %.3g rad "
      "(raw %.3g rad)\n",
      clamped, worst, worst_raw);
}

std::string Macro(const std::string& header, const std::string& name) {
  const std::string key = "#define " + name + " ";
  const auto at = header.find(key);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no macro " << name;
    return "";
  }
  const auto begin = at + key.size();
  return header.substr(begin, header.find('\n', begin) - begin);
}

// With the firmware a gait was evolved for (a best.json's episode.link),
// the expected distance at the rate is the episode through that link at the
// export's rate, and the header says which goal positions and latency.
TEST(FirmwareExport, TheDistanceAtTheRateUsesTheControllersLink) {
  const control::Controller c = Gait();
  ExportOptions o = Options(Target::kC);
  o.engine = sim::EngineKind::kNative;
  o.link.update_rate_hz = 30;  // replaced by the export's rate
  o.link.position_steps = 1024;
  o.link.latency_s = 0.01;
  const std::string h = Export(DefaultModel(), c, o).at("tetrabot_gait.h");
  sim::EpisodeSettings settings;
  settings.engine = sim::EngineKind::kNative;
  settings.link = o.link;
  settings.link.update_rate_hz = kRate;
  const sim::EpisodeResult at = sim::RunEpisode(DefaultModel(), c, settings);
  ASSERT_TRUE(at.healthy()) << at.reason;
  EXPECT_EQ(std::strtod(Macro(h, "TETRABOT_GAIT_EXPECTED_DISTANCE_AT_RATE_M").c_str(), nullptr),
            at.distance_m);
  EXPECT_NE(h.find("1024 goal positions over 300 degrees, 10 ms late"), std::string::npos) << h;
  const std::string plain = Export(DefaultModel(), c, Options(Target::kC)).at("tetrabot_gait.h");
  EXPECT_EQ(plain.find("goal positions over"), std::string::npos);
}

TEST(FirmwareExport, HeaderRecordsTheProvenance) {
  const control::Controller c = Gait();
  ExportOptions o = Options(Target::kC);
  o.engine = sim::EngineKind::kNative;
  const std::string h = Export(DefaultModel(), c, o).at("tetrabot_gait.h");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_FORMAT_VERSION"), std::to_string(kFormatVersion));
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_GENOME_HASH"), "\"" + HashText(GenomeHash(c)) + "\"");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_SPEC_HASH"),
            "\"" + HashText(io::Fnv1a64Of(model::ToYaml(DefaultModel().spec))) + "\"");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_SOURCE_COMMIT"), "\"" + std::string(SourceCommit()) + "\"");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_ENGINE"), "\"native\"");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_PERMUTATION"), "{2,0,3,1}");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_SINES_PER_MOTOR"), "2");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_RATE_HZ"), "100.0");
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_EXPECTED_DURATION_S"), "7.5");
  // the distance: the simulator's, read back exactly
  sim::EpisodeSettings settings;
  settings.engine = sim::EngineKind::kNative;
  const sim::EpisodeResult r = sim::RunEpisode(DefaultModel(), c, settings);
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_EXPECTED_STATUS"),
            "\"" + std::string(sim::ToString(r.status)) + "\"");
  EXPECT_EQ(std::strtod(Macro(h, "TETRABOT_GAIT_EXPECTED_DISTANCE_M").c_str(), nullptr),
            r.healthy() ? r.distance_m : 0.0);
  // and through the firmware link at the export's rate (simulate --update-rate 100)
  settings.link.update_rate_hz = 100.0;
  const sim::EpisodeResult at = sim::RunEpisode(DefaultModel(), c, settings);
  ASSERT_TRUE(at.healthy()) << at.reason;
  EXPECT_EQ(Macro(h, "TETRABOT_GAIT_EXPECTED_STATUS_AT_RATE"), "\"ok\"");
  EXPECT_EQ(std::strtod(Macro(h, "TETRABOT_GAIT_EXPECTED_DISTANCE_AT_RATE_M").c_str(), nullptr),
            at.distance_m);
  EXPECT_NE(at.distance_m, r.distance_m);
  // which the sketch's soft start is not part of (the header is the same in both targets)
  EXPECT_NE(h.find("Both distances are without a soft start"), std::string::npos) << h;
  EXPECT_NE(h.find("SOFT_START_S (2 s as exported)"), std::string::npos) << h;
  const double lo = std::strtod(Macro(h, "TETRABOT_GAIT_ANGLE_MIN").substr(1).c_str(), nullptr);
  EXPECT_EQ(lo, DefaultModel().spec.actuator.angle_min);
  EXPECT_EQ(std::strtod(Macro(h, "TETRABOT_GAIT_ANGLE_MAX").c_str(), nullptr),
            DefaultModel().spec.actuator.angle_max);
  // the genome hash is that of the genes alone: a permutation does not change it
  control::Controller unpermuted = c;
  unpermuted.permutation = control::kIdentityPermutation;
  EXPECT_EQ(GenomeHash(unpermuted), GenomeHash(c));
  control::Controller other = c;
  other.genome[5] = std::nextafter(other.genome[5], 10.0);
  EXPECT_NE(GenomeHash(other), GenomeHash(c));
  // no date, no path: the same inputs give the same bytes
  EXPECT_EQ(Export(DefaultModel(), c, o), Export(DefaultModel(), c, o));
}

TEST(FirmwareExport, ArduinoSketchCarriesTheCTargetByteForByte) {
  const control::Controller c = Gait();
  const Files cfiles = Export(DefaultModel(), c, Options(Target::kC));
  const Files sketch = Export(DefaultModel(), c, Options(Target::kArduinoDynamixel));
  ASSERT_EQ(sketch.size(), 3u);
  EXPECT_EQ(sketch.at("tetrabot/tetrabot_gait.h"), cfiles.at("tetrabot_gait.h"));
  EXPECT_EQ(sketch.at("tetrabot/tetrabot_gait.c"), cfiles.at("tetrabot_gait.c"));
  const std::string& ino = sketch.at("tetrabot/tetrabot.ino");
  for (const char* s :
       {"#include <Dynamixel2Arduino.h>", "#include \"tetrabot_gait.h\"", "dxl.begin(DXL_BAUD)",
        "dxl.setPortProtocolVersion(DXL_PROTOCOL)", "dxl.ping(SERVO_ID[i])",
        "dxl.torqueOff(SERVO_ID[i])", "dxl.setOperatingMode(SERVO_ID[i], OP_POSITION)",
        "dxl.torqueOn(SERVO_ID[i])", "UNIT_DEGREE", "micros()", "const float DXL_PROTOCOL = 1.0;",
        "const uint8_t SERVO_ID[TETRABOT_GAIT_MOTORS] = {1, 2, 3, 4};",
        "const int DIRECTION[TETRABOT_GAIT_MOTORS] = {1, 1, 1, 1};",
        "const float ZERO_OFFSET_DEG[TETRABOT_GAIT_MOTORS] = {150, 150, 150, 150};",
        "const unsigned long DXL_BAUD = 1000000UL;", "const float SOFT_START_S = 2.0;"}) {
    EXPECT_NE(ino.find(s), std::string::npos) << "the sketch lacks: " << s;
  }
  // another name and configuration
  ExportOptions o = Options(Target::kArduinoDynamixel);
  o.name = "walker";
  o.dynamixel.protocol = 2.0;
  o.dynamixel.ids = {11, 12, 13, 14};
  const Files walker = Export(DefaultModel(), c, o);
  ASSERT_TRUE(walker.count("walker/walker.ino"));
  EXPECT_EQ(walker.at("walker/tetrabot_gait.c"), cfiles.at("tetrabot_gait.c"));
  EXPECT_NE(walker.at("walker/walker.ino").find("const float DXL_PROTOCOL = 2.0;"),
            std::string::npos);
  EXPECT_NE(walker.at("walker/walker.ino").find("{11, 12, 13, 14}"), std::string::npos);
}

// FileNames (what the CLI checks before simulating) names exactly the files
// Export writes, for every target and another sketch name.
TEST(FirmwareExport, FileNamesAreTheFilesExportWrites) {
  const control::Controller c = control::ResolveController("demo");
  ExportOptions walker = Options(Target::kArduinoDynamixel);
  walker.name = "walker";
  walker.engine = sim::EngineKind::kNative;
  ExportOptions ctarget = Options(Target::kC);
  ctarget.engine = sim::EngineKind::kNative;
  EXPECT_EQ(FileNames(walker),
            (std::vector<std::string>{"walker/walker.ino", "walker/tetrabot_gait.h",
                                      "walker/tetrabot_gait.c"}));
  for (const ExportOptions& o : {ctarget, walker, Options(Target::kCsv)}) {
    std::vector<std::string> keys;
    for (const auto& [name, text] : Export(DefaultModel(), c, o)) keys.push_back(name);
    std::vector<std::string> names = FileNames(o);
    std::sort(names.begin(), names.end());
    EXPECT_EQ(keys, names) << kTargetNames(o.target);
  }
}

TEST(FirmwareExport, CsvHasEachUpdatesClampedSetPoints) {
  const control::Controller c = Gait();
  ExportOptions o = Options(Target::kCsv);
  const Files files = Export(DefaultModel(), c, o);
  ASSERT_EQ(files.size(), 1u);
  const std::string& csv = files.at("setpoints.csv");
  std::istringstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t,motor0_setpoint,motor1_setpoint,motor2_setpoint,motor3_setpoint");
  const model::ActuatorSpec& a = DefaultModel().spec.actuator;
  int rows = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    ASSERT_TRUE(std::getline(row, cell, ','));
    const double t = std::strtod(cell.c_str(), nullptr);
    EXPECT_EQ(t, rows / kRate);
    for (int i = 0; i < model::kMotors; ++i) {
      ASSERT_TRUE(std::getline(row, cell, ',')) << line;
      EXPECT_EQ(std::strtod(cell.c_str(), nullptr),
                std::clamp(c.SetPoint(i, t), a.angle_min, a.angle_max))
          << "row " << rows << " motor " << i;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 751);  // 0 to 7.5 s at 100 Hz, both ends
  o.duration = 1.0;
  o.rate = 1000.0;
  const std::string fast = Export(DefaultModel(), c, o).at("setpoints.csv");
  EXPECT_EQ(std::count(fast.begin(), fast.end(), '\n'), 1 + 1001);
}

TEST(FirmwareExport, BadInputIsRefusedNamingTheOptionAndTheRange) {
  const control::Controller c = Gait();
  for (const double rate : {0.0, -1.0, 1001.0, std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity()}) {
    ExportOptions o = Options(Target::kC);
    o.rate = rate;
    const std::string e = ErrorOf([&] { Export(DefaultModel(), c, o); });
    EXPECT_NE(e.find("--rate"), std::string::npos) << rate << ": " << e;
    EXPECT_NE(e.find("(0, 1000] Hz"), std::string::npos) << e;
  }
  // a rate too slow for the gait: demo's fastest sine (about 20 rad/s) needs
  // 8 samples a period
  ExportOptions slow = Options(Target::kCsv);
  slow.rate = 10.0;
  const std::string e = ErrorOf([&] { Export(DefaultModel(), c, slow); });
  EXPECT_NE(e.find("fewer than 8 times a period"), std::string::npos) << e;
  for (const double duration : {0.0, -1.0, 3601.0}) {
    ExportOptions o = Options(Target::kCsv);
    o.duration = duration;
    EXPECT_NE(ErrorOf([&] { Export(DefaultModel(), c, o); }).find("--duration"), std::string::npos);
  }
  for (const std::string& name :
       std::vector<std::string>{"", "1gait", "my gait", "a/b", std::string(64, 'a')}) {
    ExportOptions o = Options(Target::kArduinoDynamixel);
    o.name = name;
    EXPECT_NE(ErrorOf([&] { Export(DefaultModel(), c, o); }).find("--sketch"), std::string::npos)
        << name;
  }
}

// The C and the sketch through the AVR compiler of Debian's gcc-avr and
// arduino-core-avr: the C as it is, the sketch against a declaration-only
// stand-in of the Dynamixel2Arduino calls it makes (the library itself is not
// a Debian package, so nothing is linked).
TEST(FirmwareExport, CompilesForAnAvrArduino) {
  ASSERT_FALSE(std::string(TETRABOT_AVR_GCC).empty())
      << "no avr-gcc, avr-g++ and Arduino core at configure time: run scripts/setup (Debian's "
         "arduino-core-avr) and configure again";
  const control::Controller c = Gait();
  const Files files = Export(DefaultModel(), c, Options(Target::kArduinoDynamixel));
  TempDir dir;
  fs::create_directories(dir.path / "tetrabot");
  fs::create_directories(dir.path / "stub");
  for (const auto& [name, bytes] : files) WriteFile(dir.path / name, bytes);
  WriteFile(dir.path / "stub/Dynamixel2Arduino.h", R"(#pragma once
#include <Arduino.h>
enum { OP_POSITION = 3 };
enum { UNIT_RAW = 0, UNIT_PERCENT, UNIT_RPM, UNIT_DEGREE, UNIT_MILLI_AMPERE };
class Dynamixel2Arduino {
 public:
  Dynamixel2Arduino(HardwareSerial& port, int dir_pin);
  void begin(unsigned long baud);
  bool setPortProtocolVersion(float version);
  bool ping(uint8_t id);
  bool torqueOff(uint8_t id);
  bool torqueOn(uint8_t id);
  bool setOperatingMode(uint8_t id, uint8_t mode);
  bool setGoalPosition(uint8_t id, float value, uint8_t unit = UNIT_RAW);
};
)");
  const std::string d = dir.path.string();
  const std::string core = TETRABOT_ARDUINO_CORE;
  const std::string variant = TETRABOT_ARDUINO_VARIANTS "/standard";
  const std::string mcu =
      " -mmcu=atmega328p -DF_CPU=16000000L -DARDUINO=10807 -DARDUINO_AVR_UNO"
      " -DARDUINO_ARCH_AVR -Os";
  std::string log;
  EXPECT_EQ(Shell(std::string(TETRABOT_AVR_GCC) + mcu + kCFlags + " -c " + d +
                      "/tetrabot/tetrabot_gait.c -o " + d + "/gait.o",
                  &log),
            0)
      << log;
  // Arduino's preprocessing of a sketch: Arduino.h first, then the .ino as C++
  WriteFile(dir.path / "sketch.cpp",
            "#include <Arduino.h>\n#include \"" + d + "/tetrabot/tetrabot.ino\"\n");
  EXPECT_EQ(Shell(std::string(TETRABOT_AVR_GPP) + mcu +
                      " -std=gnu++11 -Wall -Wextra -Werror -fno-exceptions -I" + core + " -I" +
                      variant + " -I" + d + "/stub -I" + d + "/tetrabot -c " + d +
                      "/sketch.cpp -o " + d + "/sketch.o",
                  &log),
            0)
      << log;
}

}  // namespace
}  // namespace tetrabot::firmware
