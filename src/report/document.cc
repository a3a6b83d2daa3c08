#include "document.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "tetrabot/io/escape.h"

namespace tetrabot::report {

std::string EscapeHtml(const std::string& s) { return io::EscapeXml(s); }

namespace {

// `code` spans to <code>, the rest escaped
std::string InlineHtml(const std::string& s) {
  std::string out;
  bool code = false;
  std::string run;
  for (char c : s) {
    if (c == '`') {
      out += EscapeHtml(run);
      run.clear();
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      run += c;
    }
  }
  out += EscapeHtml(run);
  if (code) out += "</code>";
  return out;
}

// Text for Markdown, where a renderer would take a tag in it as raw HTML:
// each '<' outside code spans becomes &lt;. Code spans are found as
// CommonMark finds them (a run of backticks closed by the next run of the
// same length; a backslash escapes the punctuation after it), except that a
// span never crosses a line end here: a backtick this cannot pair is text,
// and the text after it is escaped (at worst an &lt; shown in a code span,
// never a tag outside one).
std::string MarkdownText(const std::string& s) {
  std::string out;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\\' && i + 1 < s.size() && std::ispunct(static_cast<unsigned char>(s[i + 1]))) {
      out.append(s, i, 2);  // an escaped character is text, an escaped '<' too
      i += 2;
    } else if (c == '`') {
      size_t end = i;
      while (end < s.size() && s[end] == '`') ++end;
      const size_t run = end - i;
      size_t close = std::string::npos;
      for (size_t j = end; j < s.size() && s[j] != '\n';) {
        if (s[j] != '`') {
          ++j;
          continue;
        }
        size_t k = j;
        while (k < s.size() && s[k] == '`') ++k;
        if (k - j == run) {
          close = j;
          break;
        }
        j = k;
      }
      const size_t upto = close == std::string::npos ? end : close + run;
      out.append(s, i, upto - i);  // a code span's text is shown as it is
      i = upto;
    } else {
      out += c == '<' ? std::string("&lt;") : std::string(1, c);
      ++i;
    }
  }
  return out;
}

// a path as a Markdown link's destination: anything but [A-Za-z0-9/._~-]
// percent-encoded (a space or parenthesis would end it, a '<' start a tag)
std::string LinkTarget(const std::string& path) {
  std::string out;
  for (const char c : path) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '/' || c == '.' || c == '_' || c == '~' || c == '-') {
      out += c;
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", u);
      out += buf;
    }
  }
  return out;
}

// a fence longer than any run of backticks in `text`, so no line of it ends the block
std::string Fence(const std::string& text) {
  size_t longest = 0, run = 0;
  for (const char c : text) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return std::string(std::max<size_t>(3, longest + 1), '`');
}

std::string Cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

// the SVG without its XML declaration, to inline in HTML
std::string InlineSvg(const std::string& svg) {
  const auto at = svg.find("<svg");
  return at == std::string::npos ? svg : svg.substr(at);
}

constexpr const char* kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.7em;border-bottom:2px solid #ddd;padding-bottom:.2em}
h2{font-size:1.35em;margin-top:2em;border-bottom:1px solid #eee}
h3{font-size:1.1em;margin-top:1.5em}
table{border-collapse:collapse;margin:.8em 0;font-size:.92em}
th,td{border:1px solid #ccc;padding:.3em .6em;text-align:left;vertical-align:top;overflow-wrap:anywhere}
th{background:#f3f3f3}
tr:nth-child(even) td{background:#fafafa}
code,pre{font-family:ui-monospace,SFMono-Regular,Menlo,monospace;font-size:.9em;background:#f5f5f5}
pre{padding:.6em;overflow-x:auto}
figure{margin:1em 0}
figcaption{font-size:.9em;color:#555}
svg{max-width:100%;height:auto}
td.v-reproduced{background:#e5f5e0!important}
td.v-not-reproduced{background:#fde0dd!important}
td.v-differs{background:#fff3cd!important}
)";

}  // namespace

Document::Block Document::Make(Block::Kind kind, int level, const std::string& text,
                               const std::string& extra) {
  Block b;
  b.kind = kind;
  b.level = level;
  b.text = text;
  b.extra = extra;
  return b;
}

void Document::Heading(int level, const std::string& text) {
  blocks_.push_back(Make(Block::kHeading, level, text));
}

void Document::Paragraph(const std::string& text) {
  blocks_.push_back(Make(Block::kParagraph, 0, text));
}

void Document::Bullets(const std::vector<std::string>& items) {
  Block b = Make(Block::kBullets);
  b.items = items;
  blocks_.push_back(b);
}

void Document::Table(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
  Block b = Make(Block::kTable);
  b.items = header;
  b.rows = rows;
  blocks_.push_back(b);
}

void Document::Figure(const std::string& file, const std::string& svg, const std::string& caption) {
  Block b = Make(Block::kFigure, 0, caption, file);
  blocks_.push_back(b);
  files_.push_back({file, svg});
}

void Document::Html(const std::string& html, const std::string& markdown) {
  blocks_.push_back(Make(Block::kHtml, 0, html, markdown));
}

void Document::Code(const std::string& text) { blocks_.push_back(Make(Block::kCode, 0, text)); }

std::string Document::Markdown() const {
  // (text from files, escaped for Markdown: MarkdownText, LinkTarget, Fence)
  std::string out = "# " + MarkdownText(title_) + "\n\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Block::kHeading:
        out += std::string(static_cast<size_t>(b.level), '#') + " " + MarkdownText(b.text) + "\n\n";
        break;
      case Block::kParagraph:
        out += MarkdownText(b.text) + "\n\n";
        break;
      case Block::kBullets:
        for (const auto& i : b.items) out += "- " + MarkdownText(i) + "\n";
        out += "\n";
        break;
      case Block::kTable: {
        out += "|";
        for (const auto& h : b.items) out += " " + Cell(MarkdownText(h)) + " |";
        out += "\n|";
        for (size_t i = 0; i < b.items.size(); ++i) out += "---|";
        out += "\n";
        for (const auto& r : b.rows) {
          out += "|";
          for (const auto& c : r) out += " " + Cell(MarkdownText(c)) + " |";
          out += "\n";
        }
        out += "\n";
        break;
      }
      case Block::kFigure: {
        const std::string caption = MarkdownText(b.text);
        out += "![" + caption + "](" + LinkTarget(b.extra) + ")\n\n*" + caption + "*\n\n";
        break;
      }
      case Block::kHtml:
        if (!b.extra.empty()) out += b.extra + "\n\n";
        break;
      case Block::kCode: {
        const std::string fence = Fence(b.text);
        out += fence + "\n" + b.text + "\n" + fence + "\n\n";
        break;
      }
    }
  }
  return out;
}

std::string Document::Html() const {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out +=
      "<title>" + EscapeHtml(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<h1>" + EscapeHtml(title_) + "</h1>\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Block::kHeading: {
        const std::string h = "h" + std::to_string(b.level);
        out += "<" + h + ">" + InlineHtml(b.text) + "</" + h + ">\n";
        break;
      }
      case Block::kParagraph:
        out += "<p>" + InlineHtml(b.text) + "</p>\n";
        break;
      case Block::kBullets:
        out += "<ul>\n";
        for (const auto& i : b.items) out += "<li>" + InlineHtml(i) + "</li>\n";
        out += "</ul>\n";
        break;
      case Block::kTable: {
        out += "<table>\n<tr>";
        int verdict_col = -1;
        for (size_t i = 0; i < b.items.size(); ++i) {
          if (b.items[i] == "Verdict") verdict_col = static_cast<int>(i);
          out += "<th>" + InlineHtml(b.items[i]) + "</th>";
        }
        out += "</tr>\n";
        for (const auto& r : b.rows) {
          out += "<tr>";
          for (size_t i = 0; i < r.size(); ++i) {
            std::string cls;
            if (static_cast<int>(i) == verdict_col) {
              for (const char* v : {"not reproduced", "reproduced", "differs"}) {
                if (r[i].rfind(v, 0) == 0) {
                  std::string name = v;
                  for (char& ch : name) ch = ch == ' ' ? '-' : ch;
                  cls = " class=\"v-" + name + "\"";
                  break;
                }
              }
            }
            out += "<td" + cls + ">" + InlineHtml(r[i]) + "</td>";
          }
          out += "</tr>\n";
        }
        out += "</table>\n";
        break;
      }
      case Block::kFigure:
        for (const File& f : files_) {
          if (f.name == b.extra) {
            out += "<figure>" + InlineSvg(f.text) + "<figcaption>" + InlineHtml(b.text) +
                   " (<code>" + EscapeHtml(b.extra) + "</code>)</figcaption></figure>\n";
          }
        }
        break;
      case Block::kHtml:
        out += b.text + "\n";
        break;
      case Block::kCode:
        out += "<pre>" + EscapeHtml(b.text) + "</pre>\n";
        break;
    }
  }
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace tetrabot::report
