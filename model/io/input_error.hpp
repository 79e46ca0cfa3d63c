#pragma once
// Errors about user input: every message names the file, the line (when known) and the key, and
// says what was expected. The CLI prints what() and exits non-zero; nothing is written.
#include <stdexcept>
#include <string>

#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message)
      : std::runtime_error(format(file, line, key, message)),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)) {}
  explicit InputError(const std::string& message) : std::runtime_error(message), line_(0) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  const std::string& key() const { return key_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& message) {
    // Built by append: GCC 12 warns falsely (-Wrestrict) on `"literal" + std::string`.
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) s.append(":").append(std::to_string(line));
    s.append(": ");
    if (!key.empty()) s.append("'").append(key).append("': ");
    return s.append(message);
  }
  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace foldhand::model::io

// The stages above the model name the error foldhand::InputError.
namespace foldhand {
using model::io::InputError;
}  // namespace foldhand
