// Text from files (controller and robot names, paths, notes, titles, labels)
// made safe for the pages and figures it is shown in: as HTML or SVG text or
// a quoted attribute value, and as JSON inside a <script> element. Every
// writer of HTML or SVG escapes through these, so text is shown as text and
// never run or parsed as markup.
#pragma once

#include <string>
#include <string_view>

namespace tetrabot::io {

// Text safe as HTML or SVG (XML) element content or as an attribute value in
// double or single quotes: & < > " ' become &amp; &lt; &gt; &quot; &#39;.
std::string EscapeXml(std::string_view text);

// JSON text safe inside <script type="application/json">: every '<', '>' and
// '&' (which valid JSON has only inside strings) becomes a \u escape, so no
// "</script>" or "<!--" can end or confuse the element, and U+2028 and U+2029
// become \u2028 and \u2029 (legal in JSON, line ends in older JavaScript).
// The result is the same JSON value.
std::string EscapeJsonForScript(std::string_view json);

}  // namespace tetrabot::io
