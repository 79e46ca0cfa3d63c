#pragma once
// UTF-8 well-formedness for text that enters from outside (hand files, specs, log headers), so
// that JSON writers (nlohmann::json throws on invalid UTF-8), XML exports and reports never see
// ill-formed text. The rules are RFC 3629 / Unicode Table 3-7: no overlong forms, no surrogates
// (U+D800–U+DFFF), nothing above U+10FFFF, no stray continuation bytes.
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

#include "model/io/input_error.hpp"
#include "model/io/namespace_alias.hpp"

namespace foldhand::model::io {

// Offset of the first byte that does not begin a well-formed sequence, or npos when all of `s`
// is well-formed UTF-8.
inline std::size_t utf8_invalid_at(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c == 0xE0) {
      len = 3, lo = 0xA0;  // no overlong 3-byte forms
    } else if ((c >= 0xE1 && c <= 0xEC) || c == 0xEE || c == 0xEF) {
      len = 3;
    } else if (c == 0xED) {
      len = 3, hi = 0x9F;  // no surrogates
    } else if (c == 0xF0) {
      len = 4, lo = 0x90;  // no overlong 4-byte forms
    } else if (c >= 0xF1 && c <= 0xF3) {
      len = 4;
    } else if (c == 0xF4) {
      len = 4, hi = 0x8F;  // nothing above U+10FFFF
    } else {
      return i;  // 0x80–0xC1 (continuation or overlong lead) and 0xF5–0xFF
    }
    if (i + len > n) return i;
    if (p[i + 1] < lo || p[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (p[i + k] < 0x80 || p[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string_view::npos;
}

inline bool is_valid_utf8(std::string_view s) {
  return utf8_invalid_at(s) == std::string_view::npos;
}

// `s` with only its ill-formed bytes replaced by \xNN (control characters such as newlines kept):
// what the CLI prints of any error message, whatever parser produced it.
inline std::string utf8_escape_invalid(std::string_view s) {
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t bad = utf8_invalid_at(s.substr(i));
    if (bad == std::string_view::npos) {
      out.append(s.substr(i));
      break;
    }
    out.append(s.substr(i, bad));
    char b[8];
    std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned char>(s[i + bad]));
    out += b;
    i += bad + 1;
  }
  return out;
}

// `s` made safe to print in a message: bytes that are not well-formed UTF-8, and C0 control
// characters and DEL, become \xNN; everything else is kept.
inline std::string utf8_printable(std::string_view s) {
  std::string out;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t bad = utf8_invalid_at(s.substr(i));
    const std::size_t good_end = bad == std::string_view::npos ? s.size() : i + bad;
    for (; i < good_end; ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c < 0x20 || c == 0x7F) {
        char b[8];
        std::snprintf(b, sizeof b, "\\x%02x", c);
        out += b;
      } else {
        out += s[i];
      }
    }
    if (i < s.size()) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned char>(s[i]));
      out += b;
      ++i;
    }
  }
  return out;
}

// Throws InputError(file, line, key, …) unless `s` is well-formed UTF-8; the message gives the
// byte offset and value of the first bad byte (the text itself is shown escaped).
inline void require_utf8(std::string_view s, const std::string& file, int line,
                         const std::string& key) {
  const std::size_t at = utf8_invalid_at(s);
  if (at == std::string_view::npos) return;
  char b[96];
  std::snprintf(b, sizeof b, "is not valid UTF-8 (byte 0x%02x at offset %zu)",
                static_cast<unsigned char>(s[at]), at);
  throw InputError(file, line, key, std::string(b) + ": \"" + utf8_printable(s) + "\"");
}

// The same, also refusing C0 control characters (U+0000–U+001F) and DEL, which XML 1.0 cannot
// carry even escaped and which no name needs: for names and labels.
inline void require_utf8_text(std::string_view s, const std::string& file, int line,
                              const std::string& key) {
  require_utf8(s, file, line, key);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) {
      char b[96];
      std::snprintf(b, sizeof b, "must not contain control characters (0x%02x at offset %zu)", c,
                    i);
      throw InputError(file, line, key, std::string(b) + ": \"" + utf8_printable(s) + "\"");
    }
  }
}

}  // namespace foldhand::model::io
