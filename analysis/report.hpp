// A small document model rendered both as Markdown and as self-contained HTML
// (figures referenced beside it), shared by the reproduction and Monte Carlo reports.
#pragma once

#include <string>
#include <vector>

namespace usv {

class Report {
 public:
  explicit Report(std::string title) : title_(std::move(title)) {}
  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);  // plain text; `code` spans allowed
  void bullet_list(const std::vector<std::string>& items);
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  void image(const std::string& relative_path, const std::string& caption);
  // A "Figures" heading and `note` when the figures could not be drawn (nothing when
  // note is empty), between the markers <!-- usvbench:figures --> and
  // <!-- /usvbench:figures --> (HTML comments: invisible in both renderings), which
  // `usvbench figures DIR` replaces with the images once it has drawn them.
  void figures_not_drawn(const std::string& note);
  // Heading "Figures" and one image per file, between the same markers, as Markdown
  // and as HTML (without title or page skeleton): what `usvbench figures` puts in.
  static std::string figures_markdown(const std::vector<std::string>& files);
  static std::string figures_html(const std::vector<std::string>& files);
  std::string markdown() const;
  std::string html() const;

 private:
  struct Block {
    enum Kind { Heading, Paragraph, List, Table, Image, Marker } kind;
    int level = 0;
    std::string text;
    std::vector<std::string> items;
    std::vector<std::vector<std::string>> rows;
  };
  std::string markdown_blocks() const;
  std::string html_blocks() const;
  std::string title_;
  std::vector<Block> blocks_;
};

inline constexpr const char* kFiguresBegin = "<!-- usvbench:figures -->";
inline constexpr const char* kFiguresEnd = "<!-- /usvbench:figures -->";

// Number formatting for tables: 4 significant digits, "—" for missing.
std::string fmt(double v, int digits = 4);

}  // namespace usv
