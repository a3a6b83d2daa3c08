// The inputs the fuzzers found (fuzz/regressions/READER/*, one folder per
// harness of fuzz/), read again by the same reader entry point in the
// normal build: each must give a value or an io::InputError of one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "fuzz/readers.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"

namespace tetrabot::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(TETRABOT_SOURCE_DIR) / "fuzz" / "regressions";

TEST(FuzzRegressions, EachFolderNamesAReader) {
  ASSERT_TRUE(fs::is_directory(kRegressions));
  for (const auto& dir : fs::directory_iterator(kRegressions)) {
    if (!dir.is_directory()) continue;
    const std::string name = dir.path().filename().string();
    EXPECT_TRUE(std::ranges::count(ReaderNames(), name) == 1) << name << " is no reader";
  }
}

TEST(FuzzRegressions, EachInputGivesAValueOrAOneLineInputError) {
  for (const std::string& reader : ReaderNames()) {
    if (!fs::is_directory(kRegressions / reader)) continue;
    for (const auto& file : fs::directory_iterator(kRegressions / reader)) {
      SCOPED_TRACE(file.path().string());
      try {
        Read(reader, io::ReadTextFile(file.path()));
      } catch (const io::InputError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an io::InputError: " << e.what();
      }
    }
  }
}

// the two fixes the first inputs needed: a message quoting a line break of
// the file stays one line, and a number beyond a double is refused
TEST(FuzzRegressions, AnInputErrorIsOneLine) {
  EXPECT_STREQ(io::InputError("f.yaml: unknown field 'a\nb\r'").what(),
               "f.yaml: unknown field 'a\\nb\\r'");
}

TEST(FuzzRegressions, ANumberBeyondADoubleIsAnInputError) {
  EXPECT_THROW(Read("controller", R"({"format": "tetrabot-controller", "version": 1e400})"),
               io::InputError);
}

}  // namespace
}  // namespace tetrabot::fuzz
