// Tests src/model/spec.cc and spec_yaml.cc: defaults, YAML round trip,
// strict reading and validation messages.
#include <gtest/gtest.h>

#include "../input_error.h"
#include "tetrabot/io/error.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::model {
namespace {

// the message of the InputError thrown by f, or "" if none is thrown
using tetrabot::testing::ErrorOf;

std::string DefaultWith(const std::string& from, const std::string& to) {
  std::string yaml = ToYaml(RobotSpec{});
  const auto at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return yaml.replace(at, from.size(), to);
}

TEST(RobotSpec, DefaultsAreThePapersTables) {
  const RobotSpec s;
  EXPECT_DOUBLE_EQ(s.frame.mass, 0.776);         // Table II
  EXPECT_DOUBLE_EQ(s.sphere.mass, 1.392);        // Table II
  EXPECT_DOUBLE_EQ(s.sphere.radius, 0.070);      // Table II
  EXPECT_DOUBLE_EQ(s.frame.side_length, 0.480);  // Table II
  EXPECT_DOUBLE_EQ(s.spring.stiffness, 360.0);   // Table II
  EXPECT_DOUBLE_EQ(s.contact.mu, 5.0);           // Table I
  EXPECT_DOUBLE_EQ(s.contact.mu2, 5.0);          // Table I
  EXPECT_NO_THROW(Validate(s, "default"));
}

TEST(RobotSpec, ContactAndPowerDefaultsComeFromThePaper) {
  const RobotSpec s;
  // Table I's soft CFM 0.1 with ODE's default ERP 0.2, read at dt = 1 ms, as
  // the engine-neutral stiffness and damping the spec takes:
  // kp = ERP / (CFM dt), kd = (1 - ERP) / CFM
  EXPECT_NEAR(s.contact.stiffness,
              paper::kOdeDefaultErp / (paper::kContactSoftCfm * paper::kContactReferenceDtS), 1e-9);
  EXPECT_NEAR(s.contact.damping, (1 - paper::kOdeDefaultErp) / paper::kContactSoftCfm, 1e-12);
  EXPECT_DOUBLE_EQ(s.simulation.dt, paper::kContactReferenceDtS);
  // Table III and II.E
  EXPECT_DOUBLE_EQ(s.power.standing_power, 0.77);
  EXPECT_EQ(s.power.battery_packs, 2);
  EXPECT_DOUBLE_EQ(s.power.battery_voltage, 15.0);
  EXPECT_DOUBLE_EQ(s.power.battery_capacity, 2200.0);
  // the packs at the paper's 3.00 W average last its 22 h
  EXPECT_NEAR(s.power.battery_packs * s.power.battery_voltage * s.power.battery_capacity * 1e-3 /
                  paper::kAveragePowerW,
              paper::kBatteryLifeH, 1e-12);
}

TEST(RobotSpec, YamlRoundTripIsExact) {
  RobotSpec s;
  s.spring.stiffness = 123.456789012345678;
  s.frame.mass = 0.1 + 0.2;  // not representable exactly in decimal: shortest form must round-trip
  s.genome.sines_per_motor = 4;
  const RobotSpec back = ParseRobotSpec(ToYaml(s), "roundtrip.yaml");
  EXPECT_EQ(back.spring.stiffness, s.spring.stiffness);
  EXPECT_EQ(back.frame.mass, s.frame.mass);
  EXPECT_EQ(back.genome.sines_per_motor, 4);
  EXPECT_EQ(ToYaml(back), ToYaml(s));
}

TEST(RobotSpec, EveryFieldLineCarriesUnitAndSource) {
  const std::string yaml = ToYaml(RobotSpec{});
  size_t fields = 0;
  size_t pos = 0;
  while ((pos = yaml.find("\n  ", pos)) != std::string::npos) {
    const auto end = yaml.find('\n', pos + 1);
    const std::string line = yaml.substr(pos + 1, end - pos - 1);
    EXPECT_NE(line.find("  # "), std::string::npos) << line;
    EXPECT_NE(line.find("; "), std::string::npos) << "no source: " << line;
    ++fields;
    pos = end;
  }
  EXPECT_EQ(fields, 45u);  // every field of spec.h
}

TEST(RobotSpec, ExtendsDefaultChangesOnlyGivenFields) {
  const RobotSpec s = ParseRobotSpec(
      "format: tetrabot-robot\nversion: 1\nextends: default\nspring:\n  stiffness: 400\n",
      "x.yaml");
  EXPECT_EQ(s.spring.stiffness, 400.0);
  EXPECT_EQ(s.frame.mass, RobotSpec{}.frame.mass);
}

TEST(RobotSpec, BuiltinPaperLiteralServo) {
  const RobotSpec s = ResolveRobotSpec("paper-literal-servo");
  EXPECT_DOUBLE_EQ(s.actuator.max_speed, 1.130);
  EXPECT_EQ(s.spring.stiffness, 360.0);
}

TEST(RobotSpec, MissingFieldNamesFileAndField) {
  const std::string yaml = DefaultWith("  mass: 1.392", "");
  const std::string e = ErrorOf([&] { ParseRobotSpec(yaml, "robot.yaml"); });
  EXPECT_NE(e.find("robot.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'sphere.mass' is missing"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(RobotSpec, WrongTypeNamesField) {
  const std::string e =
      ErrorOf([&] { ParseRobotSpec(DefaultWith("mass: 0.776", "mass: heavy"), "r.yaml"); });
  EXPECT_NE(e.find("r.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("'frame.mass'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number in kg"), std::string::npos) << e;
}

TEST(RobotSpec, IntegerFieldRejectsFraction) {
  const std::string e = ErrorOf(
      [&] { ParseRobotSpec(DefaultWith("sines_per_motor: 2", "sines_per_motor: 2.5"), "r.yaml"); });
  EXPECT_NE(e.find("'genome.sines_per_motor': expected an integer"), std::string::npos) << e;
}

TEST(RobotSpec, RangesAreEnforcedWithAllowedRange) {
  struct Case {
    std::string from, to, field, range;
  };
  const Case cases[] = {
      {"mass: 0.776", "mass: -1", "frame.mass", "(0, 1000] kg"},
      {"stiffness: 360", "stiffness: 0", "spring.stiffness", "(0, 1e+07] N/m"},
      {"stiffness: 360", "stiffness: -5", "spring.stiffness", "(0, 1e+07] N/m"},
      {"dt: 0.001", "dt: 0", "simulation.dt", "(0, 0.02] s"},
      {"dt: 0.001", "dt: 0.05", "simulation.dt", "(0, 0.02] s"},
      {"vertex_mass_share: 0.5", "vertex_mass_share: 1.5", "frame.vertex_mass_share", "[0, 1] 1"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ParseRobotSpec(DefaultWith(c.from, c.to), "bad.yaml"); });
    EXPECT_NE(e.find("bad.yaml: field '" + c.field + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("allowed " + c.range), std::string::npos) << e;
  }
}

TEST(RobotSpec, RelationsBetweenFieldsAreChecked) {
  RobotSpec s;
  s.spring.rest_length = 0.5;  // longer than the spring can ever be: it would never pull
  EXPECT_NE(ErrorOf([&] { Validate(s, "s"); }).find("'spring.rest_length'"), std::string::npos);
  s = RobotSpec{};
  s.actuator.angle_min = 1.0;
  s.actuator.angle_max = 0.5;
  EXPECT_NE(ErrorOf([&] { Validate(s, "s"); }).find("'actuator.angle_min'"), std::string::npos);
  s = RobotSpec{};
  s.sphere.radius = 0.2;  // does not fit inside the frame
  EXPECT_NE(ErrorOf([&] { Validate(s, "s"); }).find("'sphere.radius'"), std::string::npos);
}

TEST(RobotSpec, MalformedYamlGivesLine) {
  const std::string e =
      ErrorOf([&] { ParseRobotSpec("format: tetrabot-robot\nframe: [mass: 1\n", "m.yaml"); });
  EXPECT_NE(e.find("m.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST(RobotSpec, UnknownFieldIsAnError) {
  const std::string e =
      ErrorOf([&] { ParseRobotSpec(DefaultWith("stiffness: 360", "stifness: 360"), "t.yaml"); });
  EXPECT_NE(e.find("unknown field 'spring.stifness'"), std::string::npos) << e;
}

TEST(RobotSpec, FormatAndVersionAreChecked) {
  EXPECT_NE(ErrorOf([&] {
              ParseRobotSpec("format: other\nversion: 1\n", "f.yaml");
            }).find("field 'format'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseRobotSpec("format: tetrabot-robot\nversion: 2\n", "f.yaml");
            }).find("field 'version'"),
            std::string::npos);
}

}  // namespace
}  // namespace tetrabot::model
