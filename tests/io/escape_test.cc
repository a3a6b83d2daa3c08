// Tests src/io/escape.cc: text from files shown as text in HTML and SVG, and
// JSON that cannot end the <script> element it is embedded in.
#include "tetrabot/io/escape.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tetrabot/io/svg.h"

namespace tetrabot::io {
namespace {

// what a controller's or robot's name may hold
const std::string kImg = R"(<img src=x onerror="document.title='pwned'">)";
const std::string kScript = "</script><script>document.title='pwned'</script>";

TEST(EscapeXml, EveryMarkupCharacterBecomesAnEntity) {
  EXPECT_EQ(EscapeXml(kImg),
            "&lt;img src=x onerror=&quot;document.title=&#39;pwned&#39;&quot;&gt;");
  EXPECT_EQ(EscapeXml("a & b <b>c</b> \"d\" 'e'"),
            "a &amp; b &lt;b&gt;c&lt;/b&gt; &quot;d&quot; &#39;e&#39;");
  // an entity in the text is shown as written, not decoded
  EXPECT_EQ(EscapeXml("&lt;"), "&amp;lt;");
  EXPECT_EQ(EscapeXml("plain text, 1.5 m/s"), "plain text, 1.5 m/s");
  EXPECT_EQ(EscapeXml(""), "");
  // UTF-8 passes through
  EXPECT_EQ(EscapeXml("Δ ± 1 — ok"), "Δ ± 1 — ok");
  // nothing that could open a tag or end an attribute is left
  for (const std::string& s : {kImg, kScript, std::string("<!-- -->")}) {
    const std::string e = EscapeXml(s);
    EXPECT_EQ(e.find_first_of("<>\"'"), std::string::npos) << e;
  }
}

TEST(EscapeJsonForScript, NoScriptEndNoCommentAndTheSameJson) {
  const nlohmann::json j = {{"title", kScript},
                            {"controller", kImg + "<!--"},
                            {"robot", "a\u2028b\u2029c & d"}};
  const std::string text = j.dump();
  const std::string safe = EscapeJsonForScript(text);
  EXPECT_EQ(safe.find_first_of("<>&"), std::string::npos) << safe;
  EXPECT_EQ(safe.find("\u2028"), std::string::npos);
  EXPECT_EQ(safe.find("\u2029"), std::string::npos);
  EXPECT_NE(safe.find("\\u003c/script\\u003e"), std::string::npos) << safe;
  EXPECT_NE(safe.find("\\u2028"), std::string::npos) << safe;
  EXPECT_EQ(nlohmann::json::parse(safe), j);
  // other UTF-8 that starts with E2 (an em dash: E2 80 94) is kept
  EXPECT_EQ(EscapeJsonForScript("\"\u2014\""), "\"\u2014\"");
  // a truncated sequence at the end is kept as it is
  EXPECT_EQ(EscapeJsonForScript("\xE2\x80"), "\xE2\x80");
}

TEST(EscapeXml, SvgFiguresEscapeEveryLabelAndAttribute) {
  Plot p;
  p.title = kScript;
  p.x_label = kImg;
  p.y_label = "<b>y</b>";
  p.series.push_back({kImg, {0, 1}, {0, 1}, "red\" onload=\"alert(1)"});
  p.markers.push_back({0.5, kScript, "#000\" onclick=\"x"});
  const std::string svg = ToSvg(p);
  for (const char* bad : {"<script", "<img", "<b>", "onload=\"", "onclick=\"", "onerror=\""}) {
    EXPECT_EQ(svg.find(bad), std::string::npos) << bad << " in\n" << svg;
  }
  EXPECT_NE(svg.find("&lt;/script&gt;&lt;script&gt;document.title=&#39;pwned&#39;"),
            std::string::npos);
  EXPECT_NE(svg.find("stroke=\"red&quot; onload=&quot;alert(1)\""), std::string::npos);
}

}  // namespace
}  // namespace tetrabot::io
