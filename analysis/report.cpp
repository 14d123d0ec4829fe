#include "analysis/report.hpp"

#include <cmath>
#include <cstdio>

namespace usv {

std::string fmt(double v, int digits) {
  if (!std::isfinite(v)) return "—";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

void Report::heading(const std::string& text, int level) { blocks_.push_back({Block::Heading, level, text, {}, {}}); }
void Report::paragraph(const std::string& text) { blocks_.push_back({Block::Paragraph, 0, text, {}, {}}); }
void Report::bullet_list(const std::vector<std::string>& items) { blocks_.push_back({Block::List, 0, "", items, {}}); }
void Report::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  Block b{Block::Table, 0, "", header, rows};
  blocks_.push_back(b);
}
void Report::image(const std::string& path, const std::string& caption) {
  blocks_.push_back({Block::Image, 0, caption, {path}, {}});
}
void Report::figures_not_drawn(const std::string& note) {
  if (note.empty()) return;
  blocks_.push_back({Block::Marker, 0, kFiguresBegin, {}, {}});
  heading("Figures");
  paragraph(note);
  blocks_.push_back({Block::Marker, 0, kFiguresEnd, {}, {}});
}

namespace {
Report figures_section(const std::vector<std::string>& files) {
  Report r("");
  r.heading("Figures");
  for (const auto& f : files) r.image("figures/" + f, f);
  return r;
}
}  // namespace

std::string Report::figures_markdown(const std::vector<std::string>& files) {
  return std::string(kFiguresBegin) + "\n\n" + figures_section(files).markdown_blocks() + kFiguresEnd + "\n\n";
}
std::string Report::figures_html(const std::vector<std::string>& files) {
  return std::string(kFiguresBegin) + "\n" + figures_section(files).html_blocks() + kFiguresEnd + "\n";
}

namespace {
std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

std::string escape(const std::string& s) {
  std::string o;
  bool code = false;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '`': o += code ? "</code>" : "<code>"; code = !code; break;
      default: o += c;
    }
  }
  if (code) o += "</code>";
  return o;
}
}  // namespace

std::string Report::markdown() const { return "# " + title_ + "\n\n" + markdown_blocks(); }

std::string Report::markdown_blocks() const {
  std::string o;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case Block::Heading: o += std::string(b.level, '#') + " " + b.text + "\n\n"; break;
      case Block::Paragraph: o += b.text + "\n\n"; break;
      case Block::List:
        for (const auto& i : b.items) o += "- " + i + "\n";
        o += "\n";
        break;
      case Block::Table: {
        o += "|";
        for (const auto& h : b.items) o += " " + md_cell(h) + " |";
        o += "\n|";
        for (std::size_t i = 0; i < b.items.size(); ++i) o += " --- |";
        o += "\n";
        for (const auto& r : b.rows) {
          o += "|";
          for (const auto& c : r) o += " " + md_cell(c) + " |";
          o += "\n";
        }
        o += "\n";
        break;
      }
      case Block::Image: o += "![" + b.text + "](" + b.items[0] + ")\n\n*" + b.text + "*\n\n"; break;
      case Block::Marker: o += b.text + "\n\n"; break;
    }
  }
  return o;
}

std::string Report::html() const {
  std::string o =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title_) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;line-height:1.4}"
      "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}td,th{border:1px solid #bbb;padding:3px 7px;"
      "text-align:left}th{background:#eee}img{max-width:100%}figure{margin:1.5em 0}figcaption{font-style:italic}"
      "code{background:#f3f3f3;padding:0 3px}</style></head><body>\n<h1>" +
      escape(title_) + "</h1>\n";
  return o + html_blocks() + "</body></html>\n";
}

std::string Report::html_blocks() const {
  std::string o;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case Block::Heading: {
        const std::string l = std::to_string(b.level);
        o += "<h" + l + ">" + escape(b.text) + "</h" + l + ">\n";
        break;
      }
      case Block::Paragraph: o += "<p>" + escape(b.text) + "</p>\n"; break;
      case Block::List:
        o += "<ul>\n";
        for (const auto& i : b.items) o += "<li>" + escape(i) + "</li>\n";
        o += "</ul>\n";
        break;
      case Block::Table:
        o += "<table><tr>";
        for (const auto& h : b.items) o += "<th>" + escape(h) + "</th>";
        o += "</tr>\n";
        for (const auto& r : b.rows) {
          o += "<tr>";
          for (const auto& c : r) o += "<td>" + escape(c) + "</td>";
          o += "</tr>\n";
        }
        o += "</table>\n";
        break;
      case Block::Image:
        o += "<figure><img src=\"" + escape(b.items[0]) + "\" alt=\"" + escape(b.text) + "\"><figcaption>" +
             escape(b.text) + "</figcaption></figure>\n";
        break;
      case Block::Marker: o += b.text + "\n"; break;
    }
  }
  return o;
}

}  // namespace usv
