#pragma once
// A report as a list of blocks, rendered to Markdown and to a self-contained HTML page from the
// same content (so the two never disagree).
#include <string>
#include <vector>

namespace foldhand::studies {

struct ReportBlock {
  enum class Kind { kHeading, kParagraph, kTable, kImage, kCode } kind;
  int level = 1;                               // heading level
  std::string text;                            // heading/paragraph/code text, image caption
  std::string path;                            // image file, relative to the report
  std::vector<std::string> header;             // table
  std::vector<std::vector<std::string>> rows;  // table
};

class ReportDocument {
 public:
  void heading(int level, std::string text);
  void paragraph(std::string text);
  void table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  void image(std::string path, std::string caption);
  void code(std::string text);

  std::string markdown() const;
  std::string html(const std::string& title) const;

 private:
  std::vector<ReportBlock> blocks_;
};

}  // namespace foldhand::studies
