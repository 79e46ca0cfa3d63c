#include "model/io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::model::io {

namespace fs = std::filesystem;

std::string OutputLock::path_for(const std::string& dir) {
  fs::path p(dir);
  while (p.has_relative_path() && p.filename().empty()) p = p.parent_path();  // "out/" → "out"
  const fs::path parent = p.has_parent_path() ? p.parent_path() : fs::path(".");
  return (parent / ("." + p.filename().string() + ".lock")).string();
}

OutputLock::OutputLock(const std::string& dir, const std::string& option) : path_(path_for(dir)) {
  std::error_code ec;
  fs::create_directories(fs::path(path_).parent_path(), ec);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(dir, 0, option,
                     "cannot create the lock file " + path_ + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[32] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(dir, 0, option,
                       "another foldhand run is writing into this folder (" + path_ + " is held" +
                           (n > 0 ? " by pid " + std::string(buf, static_cast<size_t>(n)) : "") +
                           "); wait for it to finish or choose another folder");
    throw InputError(dir, 0, option, "cannot lock " + path_ + ": " + std::strerror(err));
  }
  // The folder is ours now: a killed run's staging temporaries (.NAME.tmpXXXXXX, beside files it
  // was renaming into place) would otherwise stay in it, and in the study's DIR.partial, for good.
  fs::path d(dir);
  while (d.has_relative_path() && d.filename().empty()) d = d.parent_path();  // "out/" → "out"
  remove_staging_leftovers(d.string());
  remove_staging_leftovers(d.string() + ".partial");
  // Our pid, for the message another run prints; a failure to write it changes nothing.
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace foldhand::model::io
