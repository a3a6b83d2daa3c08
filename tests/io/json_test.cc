// Strict JSON: a key written twice in one object is refused, naming it and
// where it is; equal keys in different objects are not duplicates.
#include <gtest/gtest.h>

#include "../input_error.h"
#include "tetrabot/io/json.h"

namespace tetrabot::io {
namespace {

using testing::ErrorOf;

TEST(StrictJson, ADuplicateKeyIsRefusedWithItsPlace) {
  EXPECT_EQ(ErrorOf([] { ParseJson(R"({"a": 1, "b": 2, "a": 3})", "f.json"); }),
            "f.json: key 'a' appears twice");
  EXPECT_EQ(ErrorOf([] { ParseJson(R"({"x": {"y": {"z": 1, "z": 2}}})", "f.json"); }),
            "f.json: key 'z' appears twice (in 'x.y')");
  EXPECT_EQ(ErrorOf([] { ParseJson(R"({"runs": [{"id": 1}, {"id": 2, "id": 3}]})", "f.json"); }),
            "f.json: key 'id' appears twice (in 'runs[]')");
  // equal keys in sibling objects, and after a nested object closes, are fine
  const nlohmann::json j = ParseJson(R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 3}, {"k": 4}]})",
                                     "f.json");
  EXPECT_EQ(j["b"]["k"], 2);
  EXPECT_EQ(j["c"][1]["k"], 4);
  // not JSON: the parser's own error, for each reader to word
  EXPECT_THROW(ParseJson("{\"a\": ", "f.json"), nlohmann::json::parse_error);
}

TEST(StrictJson, OrderedJsonKeepsTheFilesOrder) {
  const auto j = ParseJson<nlohmann::ordered_json>(R"({"z": 1, "a": 2})", "f.json");
  EXPECT_EQ(j.dump(), R"({"z":1,"a":2})");
  EXPECT_NE(ErrorOf([] { ParseJson<nlohmann::ordered_json>(R"({"z": 1, "z": 2})", "f.json"); }),
            "");
}

}  // namespace
}  // namespace tetrabot::io
