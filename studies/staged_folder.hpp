#pragma once
// A report folder written under a temporary name and put in place whole: a study that fails or is
// killed never leaves DIR half-written. Work goes to DIR.partial/; a run that stops leaves it
// there, and the next run resumes from it (its section cache). A previous complete DIR is copied
// in first, so its cache serves too, and stays untouched until commit() swaps the new folder in.
#include <string>

namespace foldhand::studies {

class StagedFolder {
 public:
  explicit StagedFolder(std::string final_dir);
  const std::string& path() const { return staging_; }  // DIR.partial
  const std::string& final_path() const { return final_; }
  // Puts DIR.partial in DIR's place (an atomic exchange where the file system allows it) and
  // removes the old DIR. Throws std::runtime_error on failure, leaving both folders as they were.
  void commit();

 private:
  std::string final_, staging_;
};

}  // namespace foldhand::studies
