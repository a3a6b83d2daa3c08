// A report as a list of blocks, written both as Markdown (figures as links to
// the SVG files beside it) and as one self-contained HTML page (figures
// inlined, no external resources). Internal to src/report/.
#pragma once
#include <string>
#include <vector>

namespace tetrabot::report {

class Document {
 public:
  explicit Document(std::string title) : title_(std::move(title)) {}
  void Heading(int level, const std::string& text);
  void Paragraph(const std::string& text);  // plain text; `code` spans are kept
  void Bullets(const std::vector<std::string>& items);
  void Table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows);
  // an SVG figure: `file` (relative to the report) holds `svg`
  void Figure(const std::string& file, const std::string& svg, const std::string& caption);
  // HTML only (e.g. the 3D viewer); `markdown` stands in for it in report.md
  void Html(const std::string& html, const std::string& markdown);
  void Code(const std::string& text);

  std::string Markdown() const;
  std::string Html() const;
  // the figures, to be written beside the report
  struct File {
    std::string name;
    std::string text;
  };
  const std::vector<File>& files() const { return files_; }

 private:
  struct Block {
    enum Kind { kHeading, kParagraph, kBullets, kTable, kFigure, kHtml, kCode } kind = kParagraph;
    int level = 0;
    std::string text;
    std::string extra;
    std::vector<std::string> items;
    std::vector<std::vector<std::string>> rows;
  };
  static Block Make(Block::Kind kind, int level = 0, const std::string& text = "",
                    const std::string& extra = "");
  std::string title_;
  std::vector<Block> blocks_;
  std::vector<File> files_;
};

std::string EscapeHtml(const std::string& s);

}  // namespace tetrabot::report
