#include "fuzz/readers.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <map>
#include <typeinfo>

#include "src/optimise/run_files.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/formats/replay.h"
#include "tetrabot/io/error.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/records/experiments.h"
#include "tetrabot/records/robustness.h"
#include "tetrabot/records/run.h"
#include "tetrabot/robust/conditions.h"

namespace tetrabot::fuzz {
namespace {

// Reads `text` as `file` with `parse`, writes the value with `write` and
// reads that again: an error of the second read is a RoundTripError, whose
// message also gives the written text.
template <class Parse, class Write>
void ReadAndBack(const std::string& text, const std::string& file, Parse parse, Write write) {
  const std::string written = write(parse(text, file));
  try {
    parse(written, "written " + file);
  } catch (const std::exception& e) {
    throw RoundTripError(file + " does not read back: " + e.what() + "\n" + written);
  }
}

// Runs `read` for a file the bytes may also be: its io::InputError is no
// bug, unless its message has several lines.
template <class Fn>
void MayRefuse(Fn read) {
  try {
    read();
  } catch (const io::InputError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) throw;
  }
}

// (the writers, as callables: several are overloaded)
const auto kRobotYaml = [](const model::RobotSpec& s) { return model::ToYaml(s); };
const auto kConfigYaml = [](const optimise::EvolveConfig& c) { return optimise::ToYaml(c); };
const auto kConditionsYaml = [](const robust::ConditionsSpec& c) { return robust::ToYaml(c, "  "); };
const auto kConditionsFile = [](const robust::ConditionsSpec& c) {
  return std::string("format: ") + robust::kConditionsFormat + "\nversion: " +
         std::to_string(robust::kConditionsVersion) + "\nconditions:\n" + robust::ToYaml(c, "  ");
};
const auto kControllerJson = [](const control::Controller& c) { return control::ToJson(c); };
const auto kReplayJson = [](const formats::Replay& r) { return formats::ToJson(r); };
const auto kRecordJson = [](const auto& r) { return records::ToJson(r); };
const auto kRobustnessJson = [](const records::RobustnessRecord& r) {
  return records::RobustnessJson(r.report, r.setup);
};
const auto kConditionsSection = [](const std::string& text, const std::string& source) {
  return robust::ParseConditionsText(text, source, "conditions");
};

using ReadFn = std::function<void(const std::string&)>;

const std::map<std::string, ReadFn>& Readers() {
  static const std::map<std::string, ReadFn> readers = {
      {"robot_spec",
       [](const std::string& t) { ReadAndBack(t, "robot.yaml", model::ParseRobotSpec, kRobotYaml); }},
      {"evolve_config",
       [](const std::string& t) {
         ReadAndBack(t, "evolve.yaml", optimise::ParseEvolveConfig, kConfigYaml);
       }},
      // (no writer: an experiment keeps the file's bytes as they are)
      {"experiment",
       [](const std::string& t) { experiment::ParseExperiment(t, "experiment.yaml", "quick"); }},
      // a conditions file, and the same bytes as an evolve config's section
      {"conditions",
       [](const std::string& t) {
         MayRefuse([&] {
           ReadAndBack(t, "conditions.yaml", robust::ParseConditionsFile, kConditionsFile);
         });
         ReadAndBack(t, "evolve.yaml", kConditionsSection, kConditionsYaml);
       }},
      {"controller",
       [](const std::string& t) {
         ReadAndBack(t, "controller.json", control::ParseController, kControllerJson);
       }},
      {"replay",
       [](const std::string& t) { ReadAndBack(t, "replay.json", formats::ParseReplay, kReplayJson); }},
      {"checkpoint",
       [](const std::string& t) {
         ReadAndBack(t, "checkpoint.json", optimise::ParseCheckpoint, optimise::CheckpointJson);
       }},
      // result.json (its writer takes a whole run: no round trip), verify.json
      {"run_result",
       [](const std::string& t) {
         MayRefuse([&] { records::ParseRunResult(t, "result.json"); });
         ReadAndBack(t, "verify.json", records::ParseVerify, records::VerifyJson);
       }},
      // an experiment's result.json, provenance.json and timing.json
      {"experiment_result",
       [](const std::string& t) {
         MayRefuse([&] { ReadAndBack(t, "provenance.json", records::ParseProvenance, kRecordJson); });
         MayRefuse([&] { ReadAndBack(t, "timing.json", records::ParseTiming, kRecordJson); });
         ReadAndBack(t, "result.json", records::ParseExperimentResult, kRecordJson);
       }},
      {"robustness",
       [](const std::string& t) {
         ReadAndBack(t, "robustness.json", records::ParseRobustness, kRobustnessJson);
       }},
  };
  return readers;
}

[[noreturn]] void Fail(const char* what, const std::string& message) {
  std::fprintf(stderr, "fuzz contract broken: %s: %s\n", what, message.c_str());
  std::abort();
}

}  // namespace

const std::vector<std::string>& ReaderNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, read] : Readers()) n.push_back(name);
    return n;
  }();
  return names;
}

void Read(const std::string& name, const std::string& text) {
  const auto it = Readers().find(name);
  if (it == Readers().end()) throw std::invalid_argument("no reader '" + name + "'");
  it->second(text);
}

int CheckContract(const std::string& name, const uint8_t* data, size_t size) {
  try {
    Read(name, std::string(reinterpret_cast<const char*>(data), size));
  } catch (const io::InputError& e) {
    const std::string message = e.what();
    if (message.find('\n') != std::string::npos) Fail("a message of several lines", message);
  } catch (const std::exception& e) {
    Fail(typeid(e).name(), e.what());
  } catch (...) {
    Fail("an exception not of std::exception", "");
  }
  return 0;
}

}  // namespace tetrabot::fuzz
