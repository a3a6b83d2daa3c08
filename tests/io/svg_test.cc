// Tests src/io/svg.cc: a well-formed, self-contained figure.
#include <gtest/gtest.h>

#include <cmath>

#include "tetrabot/io/svg.h"

namespace tetrabot::io {
namespace {

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(Svg, SelfContainedWithEscapedTextAndReadableTicks) {
  Plot p;
  p.title = "a < b & c";
  p.x_label = "x";
  p.y_label = "y";
  p.series.push_back({"line", {0, 5, 10}, {0, 2.5, 13}});  // y ticks every 2.5
  p.series.push_back({"dots", {1, 2, NAN}, {1, 2, 3}, "", true});
  p.markers.push_back({7.5, "mark"});
  const std::string svg = ToSvg(p);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_EQ(svg.find("href"), std::string::npos);       // nothing external
  EXPECT_EQ(Count(svg, "<circle"), 2u);                 // the non-finite point is skipped
  EXPECT_NE(svg.find(">2.5<"), std::string::npos) << "ticks of step 2.5 need a decimal";
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // the marker
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

}  // namespace
}  // namespace tetrabot::io
