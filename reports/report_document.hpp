#pragma once
// A small document model rendered twice: report.md (figures linked) and a self-contained
// report.html (PNG figures embedded as base64 data URIs, so one file travels alone).

#include <filesystem>
#include <string>
#include <vector>

namespace jamflow::reports {

struct Block {
  enum class Type { heading, paragraph, bullets, table, image, code } type;
  int level = 2;                               ///< heading level
  std::string text;                            ///< heading, paragraph, code, image caption
  std::vector<std::string> items;              ///< bullets; table header
  std::vector<std::vector<std::string>> rows;  ///< table rows
  std::string path;                            ///< image, relative to the report
};

class ReportDocument {
 public:
  void heading(std::string text, int level = 2);
  void paragraph(std::string text);
  void bullets(std::vector<std::string> items);
  void table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  void image(std::string relative_path, std::string caption);
  void code(std::string text);

  std::string markdown() const;
  /// `base` is the report's directory: images are read from there and embedded; an image
  /// that does not exist becomes a note.
  std::string html(const std::filesystem::path& base) const;

 private:
  std::vector<Block> blocks_;
};

std::string base64(const std::string& bytes);
std::string html_escape(const std::string& s);

}  // namespace jamflow::reports
