#pragma once
// One writer per output folder: two runs of `study paper`, `study sweep` or `optimize` with the
// same --out would interleave their files (sweep shards, journals, the study's staging folder).
// OutputLock takes an exclusive flock(2) on a hidden sibling file `.<name>.lock` for its
// lifetime; a second run is refused at once with an InputError naming the folder and the pid
// that holds it. The kernel drops the lock when its process dies, so a killed run never leaves a
// stale lock behind (the file itself stays, empty of meaning). Once it holds the lock it removes
// the staging temporaries a killed writer left in the folder and in its DIR.partial
// (io::remove_staging_leftovers): no live writer can own them.
#include <string>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

class OutputLock {
 public:
  // Locks `dir` (which need not exist yet; its parent is created). `option` names the command-line
  // option the folder came from, for the error ("--out").
  OutputLock(const std::string& dir, const std::string& option = "--out");
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::string& lock_path() const { return path_; }

  // The lock file's path for `dir` (for tests and messages).
  static std::string path_for(const std::string& dir);

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace foldhand::model::io
