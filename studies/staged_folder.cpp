#include "studies/staged_folder.hpp"

#include <fcntl.h>
#include <stdio.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace foldhand::studies {

namespace fs = std::filesystem;

StagedFolder::StagedFolder(std::string final_dir) : final_(std::move(final_dir)) {
  while (final_.size() > 1 && final_.back() == '/') final_.pop_back();
  staging_ = final_ + ".partial";
  fs::create_directories(fs::path(staging_));
  // Seed from the last complete folder: its cache and plots let unchanged sections be reused.
  // Files already in the staging folder (a stopped run's) are newer and win.
  if (fs::is_directory(final_))
    fs::copy(final_, staging_, fs::copy_options::recursive | fs::copy_options::skip_existing);
}

void StagedFolder::commit() {
  if (!fs::exists(final_)) {
    fs::rename(staging_, final_);
    return;
  }
  // RENAME_EXCHANGE swaps the two names in one step: DIR is complete at every moment.
  if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(staging_);  // now the old folder
    return;
  }
  if (errno != EINVAL && errno != ENOSYS)
    throw std::runtime_error("cannot put " + staging_ + " in place of " + final_ + ": " +
                             std::strerror(errno));
  // A file system without the exchange: move the old folder aside first.
  const std::string old = final_ + ".old";
  fs::remove_all(old);
  fs::rename(final_, old);
  fs::rename(staging_, final_);
  fs::remove_all(old);
}

}  // namespace foldhand::studies
