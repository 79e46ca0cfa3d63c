#include "studies/report_document.hpp"

#include <cstdio>

#include "model/io/xml_escape.hpp"

namespace foldhand::studies {
namespace {

// The inline Markdown we emit: `code` and **bold**.
std::string inline_html(const std::string& s) {
  std::string e = io::xml_escape(s), o;
  bool code = false, bold = false;
  for (size_t i = 0; i < e.size(); ++i) {
    if (e[i] == '`') {
      o += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && e[i] == '*' && i + 1 < e.size() && e[i + 1] == '*') {
      o += bold ? "</b>" : "<b>";
      bold = !bold;
      ++i;
    } else {
      o += e[i];
    }
  }
  if (code) o += "</code>";
  if (bold) o += "</b>";
  return o;
}

std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

}  // namespace

void ReportDocument::heading(int level, std::string text) {
  blocks_.push_back({ReportBlock::Kind::kHeading, level, std::move(text), {}, {}, {}});
}
void ReportDocument::paragraph(std::string text) {
  blocks_.push_back({ReportBlock::Kind::kParagraph, 0, std::move(text), {}, {}, {}});
}
void ReportDocument::table(std::vector<std::string> header,
                           std::vector<std::vector<std::string>> rows) {
  blocks_.push_back({ReportBlock::Kind::kTable, 0, {}, {}, std::move(header), std::move(rows)});
}
void ReportDocument::image(std::string path, std::string caption) {
  blocks_.push_back({ReportBlock::Kind::kImage, 0, std::move(caption), std::move(path), {}, {}});
}
void ReportDocument::code(std::string text) {
  blocks_.push_back({ReportBlock::Kind::kCode, 0, std::move(text), {}, {}, {}});
}

std::string ReportDocument::markdown() const {
  std::string o;
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        o += std::string(static_cast<size_t>(b.level), '#') + " " + b.text + "\n\n";
        break;
      case ReportBlock::Kind::kParagraph:
        o += b.text + "\n\n";
        break;
      case ReportBlock::Kind::kCode:
        o += "```\n" + b.text + "\n```\n\n";
        break;
      case ReportBlock::Kind::kImage:
        o += "![" + b.text + "](" + b.path + ")\n\n";
        break;
      case ReportBlock::Kind::kTable: {
        o += "|";
        for (const auto& h : b.header) o += " " + md_cell(h) + " |";
        o += "\n|";
        for (size_t i = 0; i < b.header.size(); ++i) o += "---|";
        o += "\n";
        for (const auto& r : b.rows) {
          o += "|";
          for (const auto& c : r) o += " " + md_cell(c) + " |";
          o += "\n";
        }
        o += "\n";
        break;
      }
    }
  }
  return o;
}

std::string ReportDocument::html(const std::string& title) const {
  std::string o =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + io::xml_escape(title) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:2em "
      "auto;line-height:1.4}table{border-collapse:collapse;margin:1em "
      "0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
      "img{max-width:100%}pre{background:#f5f5f5;padding:8px;overflow-x:auto}</style>"
      "</head><body>\n";
  for (const auto& b : blocks_) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading: {
        const std::string l = std::to_string(b.level);
        o += "<h" + l + ">" + inline_html(b.text) + "</h" + l + ">\n";
        break;
      }
      case ReportBlock::Kind::kParagraph:
        o += "<p>" + inline_html(b.text) + "</p>\n";
        break;
      case ReportBlock::Kind::kCode:
        o += "<pre>" + io::xml_escape(b.text) + "</pre>\n";
        break;
      case ReportBlock::Kind::kImage:
        o += "<figure><img src=\"" + io::xml_escape(b.path) + "\" alt=\"" + io::xml_escape(b.text) +
             "\"><figcaption>" + inline_html(b.text) + "</figcaption></figure>\n";
        break;
      case ReportBlock::Kind::kTable:
        o += "<table><tr>";
        for (const auto& h : b.header) o += "<th>" + inline_html(h) + "</th>";
        o += "</tr>\n";
        for (const auto& r : b.rows) {
          o += "<tr>";
          for (const auto& c : r) o += "<td>" + inline_html(c) + "</td>";
          o += "</tr>\n";
        }
        o += "</table>\n";
        break;
    }
  }
  return o + "</body></html>\n";
}

}  // namespace foldhand::studies
