#include "reports/report_document.hpp"

#include <fmt/core.h>

#include "reports/atomic_file.hpp"

namespace jamflow::reports {

void ReportDocument::heading(std::string text, int level) {
  blocks_.push_back({Block::Type::heading, level, std::move(text), {}, {}, {}});
}
void ReportDocument::paragraph(std::string text) {
  blocks_.push_back({Block::Type::paragraph, 0, std::move(text), {}, {}, {}});
}
void ReportDocument::bullets(std::vector<std::string> items) {
  blocks_.push_back({Block::Type::bullets, 0, "", std::move(items), {}, {}});
}
void ReportDocument::table(std::vector<std::string> header,
                           std::vector<std::vector<std::string>> rows) {
  blocks_.push_back({Block::Type::table, 0, "", std::move(header), std::move(rows), {}});
}
void ReportDocument::image(std::string relative_path, std::string caption) {
  blocks_.push_back({Block::Type::image, 0, std::move(caption), {}, {}, std::move(relative_path)});
}
void ReportDocument::code(std::string text) {
  blocks_.push_back({Block::Type::code, 0, std::move(text), {}, {}, {}});
}

namespace {
std::string md_cell(std::string s) {
  for (size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}
}  // namespace

std::string ReportDocument::markdown() const {
  std::string s;
  for (const auto& b : blocks_) {
    switch (b.type) {
      case Block::Type::heading:
        s += fmt::format("{} {}\n\n", std::string(static_cast<size_t>(b.level), '#'), b.text);
        break;
      case Block::Type::paragraph: s += b.text + "\n\n"; break;
      case Block::Type::bullets:
        for (const auto& i : b.items) s += fmt::format("- {}\n", i);
        s += "\n";
        break;
      case Block::Type::table: {
        s += "|";
        for (const auto& h : b.items) s += fmt::format(" {} |", md_cell(h));
        s += "\n|";
        for (size_t i = 0; i < b.items.size(); ++i) s += "---|";
        s += "\n";
        for (const auto& r : b.rows) {
          s += "|";
          for (const auto& c : r) s += fmt::format(" {} |", md_cell(c));
          s += "\n";
        }
        s += "\n";
        break;
      }
      case Block::Type::image: s += fmt::format("![{}]({})\n\n", b.text, b.path); break;
      case Block::Type::code:
        s += fmt::format("```\n{}{}```\n\n", b.text,
                         b.text.empty() || b.text.back() == '\n' ? "" : "\n");
        break;
    }
  }
  return s;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                 (static_cast<unsigned char>(in[i + 1]) << 8) | static_cast<unsigned char>(in[i + 2]);
    out += {t[(v >> 18) & 63], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += {t[(v >> 18) & 63], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += {t[(v >> 18) & 63], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

std::string ReportDocument::html(const std::filesystem::path& base) const {
  std::string s =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>jamflow report</title>\n"
      "<style>body{font-family:sans-serif;max-width:1300px;margin:auto;padding:1em}"
      "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:2px 6px;font-size:90%}"
      "img{max-width:100%}pre{background:#f4f4f4;padding:.5em;overflow-x:auto}</style>\n"
      "</head><body>\n";
  for (const auto& b : blocks_) {
    switch (b.type) {
      case Block::Type::heading: s += fmt::format("<h{0}>{1}</h{0}>\n", b.level, html_escape(b.text)); break;
      case Block::Type::paragraph: s += "<p>" + html_escape(b.text) + "</p>\n"; break;
      case Block::Type::bullets:
        s += "<ul>\n";
        for (const auto& i : b.items) s += "<li>" + html_escape(i) + "</li>\n";
        s += "</ul>\n";
        break;
      case Block::Type::table:
        s += "<table>\n<tr>";
        for (const auto& h : b.items) s += "<th>" + html_escape(h) + "</th>";
        s += "</tr>\n";
        for (const auto& r : b.rows) {
          s += "<tr>";
          for (const auto& c : r) s += "<td>" + html_escape(c) + "</td>";
          s += "</tr>\n";
        }
        s += "</table>\n";
        break;
      case Block::Type::image: {
        std::string data;
        try {
          data = read_file(base / b.path);
        } catch (const std::exception&) {
        }
        if (data.empty())
          s += "<p><em>figure not rendered: " + html_escape(b.path) + "</em></p>\n";
        else
          s += fmt::format("<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{}"
                           "</figcaption></figure>\n",
                           html_escape(b.text), base64(data), html_escape(b.text));
        break;
      }
      case Block::Type::code: s += "<pre>" + html_escape(b.text) + "</pre>\n"; break;
    }
  }
  return s + "</body></html>\n";
}

}  // namespace jamflow::reports
