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

// Reads `written` (a value's text, written back) with `read`: any error is a
// RoundTripError, whose message also gives the text.
template <class Fn>
void ReadBack(const std::string& what, const std::string& written, Fn read) {
  try {
    read(written, "written " + what);
  } catch (const std::exception& e) {
    throw RoundTripError(what + " does not read back: " + e.what() + "\n" + written);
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

using ReadFn = std::function<void(const std::string&)>;

const std::map<std::string, ReadFn>& Readers() {
  static const std::map<std::string, ReadFn> readers = {
      {"robot_spec",
       [](const std::string& text) {
         const auto spec = model::ParseRobotSpec(text, "robot.yaml");
         ReadBack("robot.yaml", model::ToYaml(spec), model::ParseRobotSpec);
       }},
      {"evolve_config",
       [](const std::string& text) {
         const auto config = optimise::ParseEvolveConfig(text, "evolve.yaml");
         ReadBack("evolve.yaml", optimise::ToYaml(config), optimise::ParseEvolveConfig);
       }},
      {"experiment",
       [](const std::string& text) {
         // (no writer: the file's bytes are kept as they are)
         experiment::ParseExperiment(text, "experiment.yaml", "quick");
       }},
      {"conditions",
       [](const std::string& text) {
         // a conditions file, and the same bytes as an evolve config's section
         auto read_section = [](const std::string& t, const std::string& source) {
           return robust::ParseConditionsText(t, source, "conditions");
         };
         MayRefuse([&] {
           const auto file = robust::ParseConditionsFile(text, "conditions.yaml");
           ReadBack("conditions.yaml", robust::ToYaml(file, ""), read_section);
         });
         const auto section = read_section(text, "evolve.yaml");
         ReadBack("conditions section", robust::ToYaml(section, "  "), read_section);
       }},
      {"controller",
       [](const std::string& text) {
         const auto c = control::ParseController(text, "controller.json");
         ReadBack("controller.json", control::ToJson(c), control::ParseController);
       }},
      {"replay",
       [](const std::string& text) {
         const auto r = formats::ParseReplay(text, "replay.json");
         ReadBack("replay.json", formats::ToJson(r), formats::ParseReplay);
       }},
      {"checkpoint",
       [](const std::string& text) {
         const auto c = optimise::ParseCheckpoint(text, "checkpoint.json");
         ReadBack("checkpoint.json", optimise::CheckpointJson(c), optimise::ParseCheckpoint);
       }},
      {"run_result",
       [](const std::string& text) {
         // result.json (its writer takes a whole run: no round trip), verify.json
         MayRefuse([&] {
           records::ParseRunResult(text, "result.json");
         });
         const auto v = records::ParseVerify(text, "verify.json");
         ReadBack("verify.json", records::VerifyJson(v), records::ParseVerify);
       }},
      {"experiment_result",
       [](const std::string& text) {
         // an experiment's result.json, provenance.json and timing.json
         MayRefuse([&] {
           const auto p = records::ParseProvenance(text, "provenance.json");
           ReadBack("provenance.json", records::ToJson(p), records::ParseProvenance);
         });
         MayRefuse([&] {
           const auto t = records::ParseTiming(text, "timing.json");
           ReadBack("timing.json", records::ToJson(t), records::ParseTiming);
         });
         const auto r = records::ParseExperimentResult(text, "result.json");
         ReadBack("result.json", records::ToJson(r), records::ParseExperimentResult);
       }},
      {"robustness",
       [](const std::string& text) {
         const auto r = records::ParseRobustness(text, "robustness.json");
         ReadBack("robustness.json", records::RobustnessJson(r.report, r.setup),
                  records::ParseRobustness);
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
