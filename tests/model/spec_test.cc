// Tests src/model/spec.cc and spec_yaml.cc: defaults, YAML round trip,
// strict reading and validation messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../input_error.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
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
  EXPECT_EQ(fields, 53u);  // every field of spec.h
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
      {"mass: 0.776", "mass: -1", "frame.mass", "[0.01, 100] kg"},
      // the extreme values: positive-only fields took 1e-300
      {"mass: 0.776", "mass: 1e-300", "frame.mass", "[0.01, 100] kg"},
      {"stiffness: 360", "stiffness: 0", "spring.stiffness", "[3.6, 36000] N/m"},
      {"stiffness: 360", "stiffness: -5", "spring.stiffness", "[3.6, 36000] N/m"},
      {"stiffness: 360", "stiffness: 1e-300", "spring.stiffness", "[3.6, 36000] N/m"},
      {"dt: 0.001", "dt: 0", "simulation.dt", "[1e-05, 0.02] s"},
      // the issue's: an episode of 0 steps, "healthy", 0.00 cm, exit 0
      {"dt: 0.001", "dt: 1e-300", "simulation.dt", "[1e-05, 0.02] s"},
      {"dt: 0.001", "dt: 0.05", "simulation.dt", "[1e-05, 0.02] s"},
      {"dt: 0.001", "dt: .nan", "simulation.dt", "[1e-05, 0.02] s"},
      {"gravity: 9.81", "gravity: 1e300", "simulation.gravity", "[0, 30] m/s^2"},
      {"vertex_mass_share: 0.5", "vertex_mass_share: 1.5", "frame.vertex_mass_share", "[0, 1] 1"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ParseRobotSpec(DefaultWith(c.from, c.to), "bad.yaml"); });
    EXPECT_NE(e.find("bad.yaml: field '" + c.field + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("allowed " + c.range), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

// Every field's range says where it comes from, and the default lies in it.
TEST(RobotSpec, EveryRangeHasABasisAndHoldsTheDefault) {
  const std::string md = RangesMarkdown();
  size_t rows = 0;
  for (size_t pos = md.find("\n| `"); pos != std::string::npos; pos = md.find("\n| `", pos + 1)) {
    const std::string row = md.substr(pos + 1, md.find('\n', pos + 1) - pos - 1);
    EXPECT_EQ(row.find("|  |"), std::string::npos) << "an empty cell, a range without basis: " << row;
    ++rows;
  }
  EXPECT_EQ(rows, 53u);  // every field of spec.h
  EXPECT_NO_THROW(Validate(RobotSpec{}, "default"));
}

// What follows from the physics, each with a value on both sides of its
// bound (the bound computed here from the rule's own formula).
TEST(RobotSpec, PhysicalRulesBetweenFields) {
  const auto refused = [](const RobotSpec& s, const std::string& field) {
    const std::string e = ErrorOf([&] { Validate(s, "r.yaml"); });
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    return e.find("r.yaml: field '" + field + "'") != std::string::npos &&
           e.find("allowed") != std::string::npos;
  };
  RobotSpec s;
  // the servo's range must hold the rest angle 0
  s.actuator.angle_min = 0.1;
  s.actuator.angle_max = 2.0;
  EXPECT_TRUE(refused(s, "actuator.angle_min"));
  s = RobotSpec{};
  s.actuator.angle_min = -2.0;
  s.actuator.angle_max = -0.1;
  EXPECT_TRUE(refused(s, "actuator.angle_max"));
  // a gene's bounds may not meet
  s = RobotSpec{};
  s.genome.frequency_min = s.genome.frequency_max;
  EXPECT_TRUE(refused(s, "genome.frequency_min"));
  // spring damping up to critical: 4 springs give 4k/3 and 4c/3 along any
  // axis, on the reduced mass, so c_crit = 2 sqrt(4k/3 m_r) / (4/3)
  s = RobotSpec{};
  const double m_r = s.frame.mass * s.sphere.mass / (s.frame.mass + s.sphere.mass);
  const double critical = 2 * std::sqrt(4.0 / 3 * s.spring.stiffness * m_r) / (4.0 / 3);
  EXPECT_NEAR(critical, 23.197, 1e-3);
  s.spring.damping = critical * 0.999;
  EXPECT_NO_THROW(Validate(s, "r.yaml"));
  s.spring.damping = critical * 1.001;
  EXPECT_TRUE(refused(s, "spring.damping"));
  // the penetration bound above twice the static compression
  s = RobotSpec{};
  const double sink = 2 * (s.frame.mass + s.sphere.mass) * s.simulation.gravity / 3 /
                      s.contact.stiffness;
  s.health.max_penetration = sink * 1.01;
  EXPECT_NO_THROW(Validate(s, "r.yaml"));
  s.health.max_penetration = sink * 0.99;
  EXPECT_TRUE(refused(s, "health.max_penetration"));
  // the dc servo's datasheet conserves energy: the DX-117's is 94 % of the bound
  s = RobotSpec{};
  s.actuator.servo = ServoKind::kDc;
  EXPECT_NO_THROW(Validate(s, "r.yaml"));
  s.actuator.no_load_speed = 1.01 * s.actuator.rated_voltage * s.actuator.stall_current /
                             s.actuator.stall_torque;
  EXPECT_TRUE(refused(s, "actuator.stall_torque"));
}

// The step against the stiff parts: (w dt)^2 + 2 (c/m) dt <= 1, solved for
// dt here independently of the code (the largest root of a quadratic).
TEST(RobotSpec, TimeStepIsRefusedWhereTheContactOrDriveNeedsFiner) {
  RobotSpec s;
  s.contact.stiffness = 1e6;  // a hard floor
  s.contact.damping = 100;
  const double m = s.frame.mass;  // the frame on its four vertices
  const double n = 4;
  const double a = s.contact.stiffness * n / m, b = 2 * s.contact.damping * n / m;
  const double most = (-b + std::sqrt(b * b + 4 * a)) / (2 * a);  // a h^2 + b h - 1 = 0
  EXPECT_NO_THROW(CheckTimeStep(s, most * 0.999, "--dt"));
  const std::string e = ErrorOf([&] { CheckTimeStep(s, most * 1.001, "--dt"); });
  EXPECT_NE(e.find("--dt: "), std::string::npos) << e;
  EXPECT_NE(e.find("too long for the contact"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed [1e-05, "), std::string::npos) << e;
  // in the spec it names the field
  s.simulation.dt = most * 1.001;
  EXPECT_NE(ErrorOf([&] { Validate(s, "r.yaml"); }).find("r.yaml: field 'simulation.dt'"),
            std::string::npos);
  // the default robot: the contact allows 6.63 ms, the springs 18.1 ms, the drive 19.6 ms
  s = RobotSpec{};
  EXPECT_NO_THROW(CheckTimeStep(s, 0.0066, "--dt"));
  EXPECT_NE(ErrorOf([&] { CheckTimeStep(s, 0.0067, "--dt"); }).find("contact"), std::string::npos);
  s.genome.frequency_max = 400;  // pi/4/400 = 1.96 ms
  EXPECT_NO_THROW(CheckTimeStep(s, 0.0019, "--dt"));
  EXPECT_NE(ErrorOf([&] { CheckTimeStep(s, 0.002, "--dt"); }).find("genome.frequency_max"),
            std::string::npos);
}

TEST(RobotSpec, AnEpisodeTakesOneToTenMillionSteps) {
  EXPECT_NO_THROW(CheckEpisodeSteps(0.001, 0.001, "--duration"));
  EXPECT_NO_THROW(CheckEpisodeSteps(1e4, 0.001, "--duration"));
  const std::string e = ErrorOf([] { CheckEpisodeSteps(0.0009, 0.001, "x.yaml: field 'duration'"); });
  EXPECT_NE(e.find("x.yaml: field 'duration': 0.0009 s at dt 0.001 s is 0.9 steps, allowed [1, "
                   "1e+07] steps"),
            std::string::npos)
      << e;
  EXPECT_NE(ErrorOf([] { CheckEpisodeSteps(1.1e4, 0.001, "--duration"); }).find("allowed [1, "),
            std::string::npos);
}

// docs/robot-ranges.md is what `tetrabot robot ranges` prints
TEST(RobotSpec, TheCommittedRangesPageIsTheTables) {
  EXPECT_EQ(io::ReadTextFile(TETRABOT_SOURCE_DIR "/docs/robot-ranges.md"), RangesMarkdown());
}

// scripts/mutants found these accepted silently, or refused without the file
TEST(RobotSpec, NameAndExtendsAreCheckedNamingTheFileAndField) {
  const std::string head = "format: tetrabot-robot\nversion: 2\nextends: default\n";
  for (const char* bad : {"name: [1, 2]\n", "name: ~\n", "name: {a: 1}\n"}) {
    const std::string e = ErrorOf([&] { ParseRobotSpec(head + bad, "r.yaml"); });
    EXPECT_NE(e.find("r.yaml:4: field 'name': expected a text"), std::string::npos) << bad << e;
  }
  EXPECT_EQ(ParseRobotSpec(head + "name: 12\n", "r.yaml").name, "12");
  for (const char* bad : {"12", "[1, 2]", "~", "bogus"}) {
    const std::string e = ErrorOf([&] {
      ParseRobotSpec("format: tetrabot-robot\nversion: 2\nextends: " + std::string(bad) + "\n",
                     "r.yaml");
    });
    EXPECT_NE(e.find("r.yaml:3: field 'extends': '"), std::string::npos) << bad << ": " << e;
    EXPECT_NE(e.find("is not a built-in robot, allowed default, "), std::string::npos) << e;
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
              ParseRobotSpec("format: tetrabot-robot\nversion: 3\n", "f.yaml");
            }).find("field 'version'"),
            std::string::npos);
}

// ---------------------------------------------------------------- the dc servo, version 2

// the default spec as a complete version-1 file: version 1 and without the
// fields version 2 added (the dc servo's)
std::string DefaultAsVersion1() {
  std::string yaml = DefaultWith("version: 2", "version: 1");
  std::string out;
  std::size_t pos = 0;
  while (pos < yaml.size()) {
    const std::size_t end = yaml.find('\n', pos);
    const std::string line = yaml.substr(pos, end - pos);
    bool added = false;
    for (const char* key : {"servo:", "rated_voltage:", "stall_torque:", "stall_current:",
                            "no_load_speed:", "compliance_slope:", "velocity_gain:",
                            "rotor_inertia:"}) {
      added = added || line.rfind(std::string("  ") + key, 0) == 0;
    }
    if (!added) out += line + "\n";
    pos = end == std::string::npos ? yaml.size() : end + 1;
  }
  return out;
}

TEST(RobotSpec, DcServoDefaultsAreTheDx117Datasheet) {
  const ActuatorSpec a;
  EXPECT_EQ(a.servo, ServoKind::kIdeal);  // every committed result is the ideal servo's
  EXPECT_DOUBLE_EQ(a.rated_voltage, 18.5);
  EXPECT_DOUBLE_EQ(a.stall_torque, 3.7);
  EXPECT_DOUBLE_EQ(a.stall_current, 1.9);
  EXPECT_NEAR(a.no_load_speed, 85.0 * 2 * 3.141592653589793 / 60, 0.005);  // 85 rpm
  EXPECT_NEAR(a.compliance_slope, 32 * 0.29 * 3.141592653589793 / 180, 0.0005);
  EXPECT_EQ(a.velocity_gain, 0.0);
}

TEST(RobotSpec, Version1CompleteFileReadsAsTheSameSpec) {
  const std::string v1 = DefaultAsVersion1();
  ASSERT_EQ(v1.find("servo:"), std::string::npos);
  const RobotSpec s = ParseRobotSpec(v1, "v1.yaml");
  EXPECT_EQ(ToYaml(s), ToYaml(RobotSpec{}));
  // a committed version-1 run directory's spec, too
  const RobotSpec committed =
      LoadRobotSpec(TETRABOT_SOURCE_DIR "/tests/data/evolve-v1-resume/before/robot.yaml");
  EXPECT_EQ(ToYaml(committed), ToYaml(RobotSpec{}));
  // and a version-1 file that extends a robot keeps the base's servo
  EXPECT_EQ(ParseRobotSpec("format: tetrabot-robot\nversion: 1\nextends: dx117\n", "x.yaml")
                .actuator.servo,
            ServoKind::kDc);
}

TEST(RobotSpec, Version1FileGivingANewFieldIsRefusedNamingIt) {
  const std::string e = ErrorOf([&] {
    ParseRobotSpec("format: tetrabot-robot\nversion: 1\nextends: default\nactuator:\n  servo: dc\n",
                   "old.yaml");
  });
  EXPECT_NE(e.find("old.yaml:5: unknown field 'actuator.servo' (new in version 2"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(RobotSpec, BuiltinDx117IsTheDcServo) {
  const RobotSpec s = ResolveRobotSpec("dx117");
  EXPECT_EQ(s.actuator.servo, ServoKind::kDc);
  EXPECT_EQ(s.actuator.stall_torque, 3.7);
  const auto names = BuiltinRobotNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "dx117"), names.end());
  // and it writes and reads back as itself
  EXPECT_EQ(ToYaml(ParseRobotSpec(ToYaml(s), "rt.yaml")), ToYaml(s));
}

TEST(RobotSpec, BadDcServoValuesAreRefusedWithTheFieldsRange) {
  struct Case {
    std::string from, to, field, range;
  };
  const Case cases[] = {
      {"stall_current: 1.9", "stall_current: 0", "actuator.stall_current", "[0.01, 100] A"},
      {"stall_torque: 3.7", "stall_torque: -1", "actuator.stall_torque", "[0.01, 100] N*m"},
      {"no_load_speed: 8.9", "no_load_speed: 0", "actuator.no_load_speed", "[0.1, 100] rad/s"},
      {"rotor_inertia: 1e-07", "rotor_inertia: 0", "actuator.rotor_inertia",
       "[1e-10, 0.0001] kg*m^2"},
      {"compliance_slope: 0.162", "compliance_slope: 0", "actuator.compliance_slope",
       "[0.001, 6.3] rad"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ParseRobotSpec(DefaultWith(c.from, c.to), "bad.yaml"); });
    EXPECT_NE(e.find("bad.yaml: field '" + c.field + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("allowed " + c.range), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  const std::string e =
      ErrorOf([&] { ParseRobotSpec(DefaultWith("servo: ideal", "servo: stepper"), "bad.yaml"); });
  EXPECT_NE(e.find("field 'actuator.servo': 'stepper' is not allowed, allowed ideal, dc"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace tetrabot::model
