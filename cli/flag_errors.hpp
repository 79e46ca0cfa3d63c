#pragma once
// Library errors name the library's own keys — the option struct's field (`palm_rows`,
// `repeats`) — since a library does not know how it was called (issue 17, point 5). A
// subcommand, which knows which flag set each field, runs the library call through
// `with_flag_names` and the user reads the flag (`'--palm-rows': expected 2…256 rows`).
#include <map>
#include <string>
#include <utility>

#include "model/io/input_error.hpp"

namespace foldhand::cli {

// Field → flag, for one subcommand.
using FlagNames = std::map<std::string, std::string>;

// The same error with the key `flags` maps it to; errors about a file (they name one) or with a
// key the subcommand did not set pass unchanged.
inline InputError with_flag_name(const InputError& e, const FlagNames& flags) {
  const auto it = flags.find(e.key());
  if (!e.file().empty() || e.line() != 0 || it == flags.end()) return e;
  // what() is "<input>: 'KEY': MESSAGE" for an error without a file (InputError::format).
  const std::string prefix = "<input>: '" + e.key() + "': ", what = e.what();
  return InputError("", 0, it->second,
                    what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
}

// f(), with its InputError's key renamed to the flag.
template <typename F>
decltype(auto) with_flag_names(const FlagNames& flags, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError& e) {
    throw with_flag_name(e, flags);
  }
}

}  // namespace foldhand::cli
