// Result records: one field table drives the writer and the typed reader, so
// a record survives a round trip, and a reader meeting a file without a
// field, or with a value of the wrong type, names the file and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "../input_error.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/record.h"
#include "tetrabot/records/episode.h"
#include "tetrabot/records/experiments.h"
#include "tetrabot/records/run.h"

namespace tetrabot::records {
namespace {

namespace fs = std::filesystem;
using io::Json;
using testing::ErrorOf;

sim::EpisodeResult ShortEpisode() {
  sim::EpisodeSettings s;
  s.duration = 0.5;
  return sim::RunEpisode(model::Compile(model::RobotSpec{}), control::ResolveController("demo"), s);
}

TEST(EpisodeRecord, RoundTripsThroughItsTable) {
  const sim::EpisodeResult r = ShortEpisode();
  ASSERT_TRUE(r.healthy());
  const Json j = io::Write(r, EpisodeFields());
  EXPECT_EQ(j.at("steps").get<int>(), r.steps);
  EXPECT_EQ(j.at("distance_cm").get<double>(), r.distance_m * 100);  // the file's unit
  EXPECT_EQ(j.at("status").get<std::string>(), "ok");
  EXPECT_TRUE(j.at("healthy").get<bool>());
  const sim::EpisodeResult back = io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"f.json", ""});
  EXPECT_EQ(back.steps, r.steps);
  EXPECT_NEAR(back.distance_m, r.distance_m, 1e-15);
  EXPECT_EQ(back.frame_final.position, r.frame_final.position);
  EXPECT_EQ(back.start_position, r.start_position);
  EXPECT_EQ(io::Write(back, EpisodeFields()), j);
}

TEST(EpisodeRecord, AnUnhealthyStatusIsReadBackByItsName) {
  sim::EpisodeResult r;
  r.status = sim::Status::kPenetration;
  r.reason = "vertex 2 1 m deep";
  const Json j = io::Write(r, EpisodeFields());
  EXPECT_FALSE(j.at("healthy").get<bool>());
  const auto back = io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"f.json", ""});
  EXPECT_EQ(back.status, sim::Status::kPenetration);
  EXPECT_EQ(back.reason, r.reason);
  Json bad = j;
  bad["status"] = "exploded";
  EXPECT_NE(ErrorOf([&] {
              io::Read<sim::EpisodeResult>(bad, EpisodeFields(), {"f.json", "e"});
            }).find("f.json: field 'e.status': 'exploded' is not a status"),
            std::string::npos);
}

TEST(EpisodeRecord, AMissingOrMistypedFieldNamesTheFileAndTheField) {
  Json j = io::Write(ShortEpisode(), EpisodeFields());
  j.erase("max_hop_cm");
  EXPECT_EQ(ErrorOf([&] {
              io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"dir/result.json", "episode"});
            }),
            "dir/result.json: field 'episode.max_hop_cm': missing");
  j = io::Write(ShortEpisode(), EpisodeFields());
  j["steps"] = "many";
  EXPECT_EQ(ErrorOf([&] {
              io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"r.json", ""});
            }),
            "r.json: field 'steps': expected an integer");
  j = io::Write(ShortEpisode(), EpisodeFields());
  j["end_position_m"] = Json::array({1.0, 2.0});
  EXPECT_EQ(ErrorOf([&] {
              io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"r.json", ""});
            }),
            "r.json: field 'end_position_m': expected 3 values");
}

TEST(EpisodeRecord, CsvHasOneColumnPerScalarFieldInTableOrder) {
  const sim::EpisodeResult r = ShortEpisode();
  const std::string header = io::CsvHeader(EpisodeFields());
  EXPECT_EQ(header.rfind("duration_s,dt_s,steps,healthy,status,reason,", 0), 0u) << header;
  EXPECT_EQ(header.find("start_position_m"), std::string::npos) << "a vector is not a column";
  const std::string row = io::CsvRow(r, EpisodeFields());
  const auto count = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(count(row), count(header));
  EXPECT_NE(row.find(",ok,,"), std::string::npos) << row;  // status, then an empty reason
}

TEST(Record, TextWithCommasIsQuotedInCsvAndNonFiniteNumbersAreNull) {
  EXPECT_EQ(io::CsvCell(Json("a,b \"c\"")), "\"a,b \"\"c\"\"\"");
  EXPECT_EQ(io::CsvCell(Json(0.1)), "0.1");
  analysis::PowerResult p;
  p.cost_of_transport = std::numeric_limits<double>::infinity();
  const Json j = io::Write(p, PowerFields());
  EXPECT_TRUE(j.at("cost_of_transport").is_null());
  const auto back = io::Read<analysis::PowerResult>(j, PowerFields(), {"p.json", ""});
  EXPECT_TRUE(std::isinf(back.cost_of_transport));
}

TEST(Record, AnOptionalFieldIsWrittenOnlyWhereItIsPresent) {
  FrequencyMatch none;
  none.frequency_hz = 3.5;
  const Json j = io::Write(none, MatchFields());
  EXPECT_EQ(j.dump(), R"({"frequency_hz":3.5,"natural":null})");
  EXPECT_FALSE(io::Read<FrequencyMatch>(j, MatchFields(), {"m.json", ""}).natural.has_value());
  FrequencyMatch some = none;
  some.natural = "vertical";
  some.index = 0;  // matched: its place among the natural frequencies
  some.natural_hz = 3.3;
  some.ratio = 3.5 / 3.3;
  const Json k = io::Write(some, MatchFields());
  const FrequencyMatch back = io::Read<FrequencyMatch>(k, MatchFields(), {"m.json", ""});
  ASSERT_TRUE(back.natural.has_value());
  EXPECT_EQ(*back.natural, "vertical");
  EXPECT_EQ(back.ratio, some.ratio);
}

TEST(Record, NullIsANumberOnlyWhereAFieldMayBeInfinite) {
  Json j = io::Write(ShortEpisode(), EpisodeFields());
  j["distance_cm"] = nullptr;
  EXPECT_EQ(ErrorOf([&] {
              io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"r.json", ""});
            }),
            "r.json: field 'distance_cm': expected a number");
}

TEST(Record, AnIntegerTooLargeForItsFieldIsRefusedNotTruncated) {
  Json j = io::Write(ShortEpisode(), EpisodeFields());
  j["steps"] = 1LL << 40;
  EXPECT_NE(ErrorOf([&] {
              io::Read<sim::EpisodeResult>(j, EpisodeFields(), {"r.json", ""});
            }).find("r.json: field 'steps': out of range"),
            std::string::npos);
}

TEST(Record, AnOptionalFieldMustBeThereWhereTheRecordSaysItHasAPlace) {
  analysis::PowerResult p;
  p.healthy = false;
  p.reason = "speed";
  Json j = io::Write(p, PowerFields());
  ASSERT_TRUE(j.contains("reason"));
  j.erase("reason");
  EXPECT_EQ(ErrorOf([&] {
              io::Read<analysis::PowerResult>(j, PowerFields(), {"p.json", ""});
            }),
            "p.json: field 'reason': missing");
  analysis::PowerResult healthy;
  EXPECT_FALSE(io::Write(healthy, PowerFields()).contains("reason"));
}

TEST(ExperimentRecord, TimingWhoseTotalsDisagreeWithItsSessionsIsRefused) {
  const std::string text = R"({"sessions": [{"started_utc": "t", "threads": 2, "end": "finished",
      "wall_s": 1.5, "ended_utc": "u"}], "wall_s": 9.0, "complete": true, "threads": 2})";
  EXPECT_NE(ErrorOf([&] {
              ParseTiming(text, "timing.json");
            }).find("timing.json: field 'wall_s': the sessions give wall_s 1.5"),
            std::string::npos);
}

// Every committed experiment result is read and written back to the same
// bytes: the tables are the schema of the files, both ways.
TEST(ExperimentRecord, EveryCommittedResultRoundTripsByteForByte) {
  int files = 0;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(TETRABOT_SOURCE_DIR) / "docs" / "results")) {
    if (e.path().filename() != "result.json" ||
        !fs::exists(e.path().parent_path() / "experiment.yaml")) {
      continue;
    }
    const std::string text = io::ReadTextFile(e.path().string());
    const ExperimentResult r = ParseExperimentResult(text, e.path().string());
    EXPECT_EQ(ToJson(r), text) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 17) << "eight experiments in docs/results/paper, nine in quick";
}

// A provenance of version 1 (before engines) is ODE's; version 1 has no
// engine field, and an unknown engine is refused naming the field.
TEST(ExperimentRecord, AVersion1ProvenanceIsOdesAndAnUnknownEngineIsRefused) {
  const std::string v1 =
      R"({"format": "tetrabot-provenance", "version": 1, "command": "c", "file": "f",)"
      R"( "scale": "quick", "tetrabot_version": "0.1.0", "source_commit": "x",)"
      R"( "started_utc": "t"})";
  const Provenance p = ParseProvenance(v1, "p.json");
  EXPECT_EQ(p.engine, sim::EngineKind::kOde);
  EXPECT_NE(ToJson(p).find("\"engine\": \"ode\""), std::string::npos);
  std::string with = v1;
  with.replace(with.find("\"command\""), 0, "\"engine\": \"ode\", ");
  EXPECT_NE(ErrorOf([&] { ParseProvenance(with, "p.json"); }).find("p.json: field 'engine'"),
            std::string::npos);
  std::string v2 = ToJson(p);
  v2.replace(v2.find("\"ode\""), 5, "\"bullet\"");
  EXPECT_NE(ErrorOf([&] { ParseProvenance(v2, "p.json"); }).find("field 'engine'"),
            std::string::npos);
  EXPECT_EQ(ParseProvenance(ToJson(p), "p.json").engine, sim::EngineKind::kOde);
  // a version this program does not read
  std::string v3 = ToJson(p);
  v3.replace(v3.find("\"version\": 2"), 12, "\"version\": 3");
  EXPECT_NE(ErrorOf([&] { ParseProvenance(v3, "p.json"); }).find("p.json: field 'version'"),
            std::string::npos);
}

// provenance.json and timing.json too, the hand-amended ones of the paper
// set (notes, a resume, a session reconstructed) among them
TEST(ExperimentRecord, EveryCommittedProvenanceAndTimingRoundTripsByteForByte) {
  int files = 0;
  for (const auto& e :
       fs::recursive_directory_iterator(fs::path(TETRABOT_SOURCE_DIR) / "docs" / "results")) {
    const std::string name = e.path().filename().string();
    if (name != "provenance.json" && name != "timing.json") continue;
    const std::string text = io::ReadTextFile(e.path().string());
    if (name == "provenance.json") {
      EXPECT_EQ(ToJson(ParseProvenance(text, e.path().string())), text) << e.path();
      ++files;
    } else if (name == "timing.json") {
      const Timing t = ParseTiming(text, e.path().string());
      EXPECT_EQ(ToJson(t), text) << e.path();
      Timing total = t;
      total.Total();
      EXPECT_EQ(ToJson(total), text) << e.path() << ": wall_s, complete, threads follow";
      ++files;
    }
  }
  EXPECT_EQ(files, 34);  // two per experiment: result.json's 17
}

TEST(ExperimentRecord, AResultOfAnotherFormatOrAnUnknownKindIsRefused) {
  EXPECT_EQ(ErrorOf([] { ParseExperimentResult(R"({"format": "x"})", "r.json"); }),
            "r.json: format: expected 'tetrabot-experiment-result'");
  const std::string unknown =
      R"({"format": "tetrabot-experiment-result", "version": 1, "experiment": "e",
          "kind": "juggling", "title": "", "description": "", "scale": "tiny", "robot": "default"})";
  EXPECT_NE(ErrorOf([&] {
              ParseExperimentResult(unknown, "r.json");
            }).find("r.json: field 'kind': not a kind, allowed optimisers, best-gait"),
            std::string::npos);
}

}  // namespace
}  // namespace tetrabot::records

namespace tetrabot::records {
namespace {

// A committed result, edited; the message of reading it back.
std::string ResultError(const std::string& experiment,
                        const std::function<void(io::Json&)>& edit) {
  const fs::path file =
      fs::path(TETRABOT_SOURCE_DIR) / "docs" / "results" / "quick" / experiment / "result.json";
  io::Json j = io::Json::parse(io::ReadTextFile(file.string()));
  edit(j);
  return ErrorOf([&] { ParseExperimentResult(j.dump(1), "r.json"); });
}

// Wrong records that were read as if right (issue 19): each is refused with
// one line naming the file, the field and what is allowed.
TEST(ExperimentRecord, AnUnknownFieldIsRefusedAtEveryLevel) {
  EXPECT_EQ(ResultError("best-gait", [](io::Json& j) { j["tittle"] = "x"; }).rfind(
                "r.json: field 'tittle': unknown field, allowed format, version, experiment", 0),
            0u);
  EXPECT_NE(ResultError("best-gait", [](io::Json& j) {
              j["episode"]["distanse_cm"] = 1;
            }).find("r.json: field 'episode.distanse_cm': unknown field, allowed duration_s"),
            std::string::npos);
  // a field of another kind of experiment is no field of this one
  EXPECT_NE(ResultError("best-gait", [](io::Json& j) { j["runs"] = io::Json::array(); })
                .find("field 'runs': unknown field"),
            std::string::npos);
  // the committed records still read (every field known)
  EXPECT_EQ(ResultError("robust", [](io::Json&) {}), "");
  EXPECT_EQ(ResultError("optimisers", [](io::Json&) {}), "");
}

TEST(ExperimentRecord, ACountIsNotNegativeAndAShareIsInZeroToOne) {
  const std::string count = ResultError("robust", [](io::Json& j) { j["settings"]["sines"] = -1; });
  EXPECT_EQ(count, "r.json: field 'settings.sines': must be >= 1, is -1") << count;
  const std::string zero = ResultError("robust", [](io::Json& j) { j["settings"]["population"] = 0; });
  EXPECT_EQ(zero, "r.json: field 'settings.population': must be >= 1, is 0") << zero;
  const std::string seed = ResultError("robust", [](io::Json& j) { j["settings"]["seeds"][1] = -3; });
  EXPECT_EQ(seed, "r.json: field 'settings.seeds[1]': must be an integer >= 0, is -3") << seed;
  const std::string share = ResultError("engines", [](io::Json& j) {
    j["agreement"][0]["share_at_least_half"] = 1.5;
  });
  EXPECT_EQ(share, "r.json: field 'agreement[0].share_at_least_half': a share, must be in [0, 1], is 1.5")
      << share;
  const std::string fraction = ResultError("best-gait", [](io::Json& j) {
    j["episode"]["airborne_fraction"] = -0.25;
  });
  EXPECT_EQ(fraction, "r.json: field 'episode.airborne_fraction': a share, must be in [0, 1], is -0.25")
      << fraction;
}

TEST(ExperimentRecord, ListsThatGoTogetherHaveOneValueEach) {
  const std::string path = ResultError("prototype-gait", [](io::Json& j) {
    j["permutations"][0]["path"]["y_m"].push_back(0.5);
  });
  EXPECT_NE(path.find("r.json: field 'permutations[0].path.y_m': has "), std::string::npos) << path;
  EXPECT_NE(path.find("allowed one each"), std::string::npos) << path;
  const std::string motors = ResultError("best-gait", [](io::Json& j) {
    j["resonance"]["motors"].push_back(j["resonance"]["motors"][0]);
  });
  EXPECT_EQ(motors, "r.json: field 'resonance.motors': has 5 motors, allowed 4") << motors;
  const std::string curve = ResultError("optimisers", [](io::Json& j) {
    j["runs"][0]["curve"]["simulations"].erase(0);
  });
  EXPECT_NE(curve.find("r.json: field 'runs[0].curve.best_cm': has "), std::string::npos) << curve;
  const std::string sweep = ResultError("robust", [](io::Json& j) {
    j["runs"][0]["robustness"]["sweeps"][0]["distances_cm"].push_back(1.0);
  });
  EXPECT_NE(sweep.find("field 'runs[0].robustness.sweeps[0].distances_cm': has "), std::string::npos)
      << sweep;
}

TEST(RunRecord, AnUnknownFieldInResultJsonIsRefused) {
  const fs::path dir = fs::temp_directory_path() / "tetrabot-record-test-run";
  fs::create_directories(dir);
  const std::string file = (dir / "result.json").string();
  RunResultRecord record;
  record.counts.evaluations = 8;
  io::Json j = io::Write(record, RunResultFields());
  j["format"] = "tetrabot-result";
  j["version"] = kRunResultVersion;
  ASSERT_EQ(ErrorOf([&] {
              io::WriteFileAtomically(file, j.dump(1));
              ReadRunResult(file);
            }),
            "");
  j["counts"]["simulatons"] = 3;
  io::WriteFileAtomically(file, j.dump(1));
  EXPECT_EQ(ErrorOf([&] { ReadRunResult(file); }).rfind(
                file + ": field 'counts.simulatons': unknown field, allowed evaluations", 0),
            0u);
  j["counts"].erase("simulatons");
  j["finishd"] = true;
  io::WriteFileAtomically(file, j.dump(1));
  EXPECT_EQ(ErrorOf([&] { ReadRunResult(file); }).rfind(file + ": field 'finishd': unknown field", 0),
            0u);
  j.erase("finishd");
  j["counts"]["unhealthy"] = -2;
  io::WriteFileAtomically(file, j.dump(1));
  EXPECT_EQ(ErrorOf([&] { ReadRunResult(file); }),
            file + ": field 'counts.unhealthy': must be an integer >= 0, is -2");
  // a part is never more than its whole
  j["counts"]["simulations"] = 3;
  j["counts"]["unhealthy"] = 5;
  io::WriteFileAtomically(file, j.dump(1));
  EXPECT_EQ(ErrorOf([&] { ReadRunResult(file); }),
            file + ": field 'counts.unhealthy': is 5, allowed at most the 3 simulations");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tetrabot::records
