// The reports committed under docs/results/ are remade by `tetrabot report`
// from their committed records, byte for byte: a change to the report writer
// or to a result record that alters a committed report fails here, and the
// report must then be remade (and its experiments rerun if results changed).
#include "cli_fixture.h"

namespace {

using namespace tetrabot_cli_test;  // NOLINT(google-build-using-namespace)

class ResultsCliTest : public CliTest {};

std::vector<fs::path> CommittedReports() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(TETRABOT_SOURCE_DIR) / "docs" / "results")) {
    if (e.is_directory() && fs::exists(e.path() / "report.md")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// every file `tetrabot report` writes: the pages and their figures
std::map<std::string, std::string> Pages(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const char* page : {"report.md", "report.html"}) out[page] = ReadFile(dir / page);
  if (fs::exists(dir / "figures")) {
    for (const auto& e : fs::directory_iterator(dir / "figures")) {
      out["figures/" + e.path().filename().string()] = ReadFile(e.path());
    }
  }
  return out;
}

TEST_F(ResultsCliTest, EveryCommittedReportIsRemadeByteForByteFromItsRecords) {
  const std::vector<fs::path> reports = CommittedReports();
  ASSERT_GE(reports.size(), 2u) << "docs/results/paper and docs/results/quick";
  for (const fs::path& committed : reports) {
    const fs::path copy = dir_ / committed.filename();
    fs::copy(committed, copy, fs::copy_options::recursive);
    fs::remove(copy / "report.md");
    fs::remove(copy / "report.html");
    fs::remove_all(copy / "figures");
    const RunResult r = Run({"report", copy.string()});
    ASSERT_EQ(r.exit_code, 0) << committed << ": " << Describe(r);
    const auto want = Pages(committed);
    const auto got = Pages(copy);
    ASSERT_EQ(got.size(), want.size()) << committed << ": another set of figures";
    for (const auto& [name, text] : want) {
      ASSERT_TRUE(got.count(name)) << committed / name << " is not made any more";
      EXPECT_TRUE(got.at(name) == text)
          << committed / name << " differs from what tetrabot report makes from the records";
    }
  }
}

TEST_F(ResultsCliTest, AReportOfARecordWithoutAFieldNamesTheFileAndTheField) {
  const fs::path committed = fs::path(TETRABOT_SOURCE_DIR) / "docs" / "results" / "paper";
  fs::copy(committed, dir_ / "paper", fs::copy_options::recursive);
  const fs::path result = dir_ / "paper" / "best-gait" / "result.json";
  const std::string text = ReadFile(result);
  const std::string field = "\"max_hop_cm\"";
  const size_t at = text.find(field);
  ASSERT_NE(at, std::string::npos);
  // rename the episode's max_hop_cm (its first occurrence)
  Write("paper/best-gait/result.json",
        text.substr(0, at) + "\"max_hop_xx\"" + text.substr(at + field.size()));
  const RunResult r = Run({"report", (dir_ / "paper").string()});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("best-gait/result.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("episode.max_hop_cm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
}

}  // namespace
