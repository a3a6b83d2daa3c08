// Tests the viewer's pages (viewer/viewer.h): self-contained, the replays
// embedded so that no text in them can end the <script> element, and the
// inlined bundle safe to inline. The page in a browser: tests/web.
#include "tetrabot/viewer/viewer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <string>

namespace tetrabot::viewer {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const std::string kHostile =
    R"({"format":"tetrabot-replay","title":"</script><script>alert(1)</script><!-- & >"})";

TEST(Viewer, JsonInAScriptCannotEndIt) {
  const std::string safe = EscapeJsonForScript(kHostile);
  EXPECT_EQ(safe.find('<'), std::string::npos) << safe;
  EXPECT_EQ(safe.find('>'), std::string::npos) << safe;
  // and it is still the same JSON
  EXPECT_EQ(nlohmann::json::parse(safe), nlohmann::json::parse(kHostile));
}

TEST(Viewer, PageHoldsTheBundleAndEachReplayOnce) {
  const std::string page = PageHtml({kHostile, R"({"b":2})"}, "A <b>title</b> & more");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<title>A &lt;b&gt;title&lt;/b&gt; &amp; more</title>"), std::string::npos);
  EXPECT_EQ(Count(page, "class=\"tetrabot-replay\""), 2u);
  EXPECT_EQ(Count(page, "data-tetrabot-viewer></div>"), 1u);
  // the only </script> are the ends of the three scripts (two replays, the bundle)
  EXPECT_EQ(Count(Lower(page), "</script"), 3u);
  EXPECT_EQ(page.find("<!--"), std::string::npos);
  EXPECT_NE(page.find(std::string(BundleScript())), std::string::npos);
  // nothing to fetch: no external script, stylesheet or image
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
}

TEST(Viewer, BundleIsTheViewerAndSafeToInline) {
  const std::string b(BundleScript());
  EXPECT_GT(b.size(), 100000u) << "three.js is missing from the bundle";
  EXPECT_NE(b.find("tetrabotViewer"), std::string::npos);
  EXPECT_EQ(Lower(b).find("</script"), std::string::npos);
  EXPECT_EQ(b.find("<!--"), std::string::npos);
  EXPECT_TRUE(std::all_of(b.begin(), b.end(), [](unsigned char c) { return c < 128; }));
}

TEST(Viewer, EmbedIsAFragmentWithTheGivenId) {
  const std::string html = EmbedHtml({R"({"a":1})"}, "best-gait");
  EXPECT_EQ(html.find("<html"), std::string::npos);
  EXPECT_NE(html.find("<div id=\"best-gait\" data-tetrabot-viewer>"), std::string::npos);
  EXPECT_NE(html.find("data-for=\"best-gait\""), std::string::npos);
  EXPECT_THROW(EmbedHtml({R"({"a":1})"}, "bad id\""), std::invalid_argument);
  EXPECT_THROW(EmbedHtml({R"({"a":1})"}, "1st"), std::invalid_argument);
  EXPECT_THROW(EmbedHtml({}, "x"), std::invalid_argument);
  EXPECT_THROW(PageHtml({}, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace tetrabot::viewer
