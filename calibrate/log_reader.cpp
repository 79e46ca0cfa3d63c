// Lab log readers: delimiter and header detection, unit parsing, strict numeric parsing.
#include "calibrate/log_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "model/io/ascii_text.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"

namespace foldhand::calibrate {

namespace {

// A line of the log: a view into the text (a 200 MB log is not copied line by line).
struct Line {
  int number;
  std::string_view text;
};

// The lines of a text, read on demand: the layout search looks at the first few (kept, so it can
// look back and ahead), the data rows are then read one at a time and not kept, so a large log
// costs its values, not a second copy of its lines.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {
    // A UTF-8 byte-order mark is common in exported spreadsheets.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }
  // Line i of the kept ones, reading on as far as needed; false past the end of the text.
  bool has(size_t i) {
    while (kept_.size() <= i) {
      Line l;
      if (!read(l)) return false;
      kept_.push_back(l);
    }
    return true;
  }
  const Line& operator[](size_t i) const { return kept_[i]; }
  // From kept line i on, every line in turn (the kept ones, then those not yet read).
  void rewind_to(size_t i) { next_kept_ = i; }
  bool next(Line& l) {
    if (next_kept_ < kept_.size()) {
      l = kept_[next_kept_++];
      return true;
    }
    return read(l);
  }
  // Newlines not yet read: an upper bound on the rows to come.
  size_t remaining_newlines() const {
    return done_ ? 0 : static_cast<size_t>(std::count(text_.begin() + pos_, text_.end(), '\n'));
  }

 private:
  bool read(Line& out) {
    if (done_) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    std::string_view l = text_.substr(pos_, end - pos_);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    out = {number_++, l};
    if (end == text_.size())
      done_ = true;
    else
      pos_ = end + 1;
    return true;
  }
  std::string_view text_;
  size_t pos_ = 0;
  int number_ = 1;
  bool done_ = false;
  std::vector<Line> kept_;
  size_t next_kept_ = 0;
};

// Splits one record; double quotes protect delimiters, "" inside quotes is a literal quote.
// Returns false on an unterminated quote.
bool split_fields(std::string_view line, char delim, std::vector<std::string>& fields) {
  fields.clear();
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == delim) {
      fields.push_back(io::ascii_trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) return false;
  fields.push_back(io::ascii_trim(cur));
  // A trailing delimiter (common in exports) leaves one empty field; drop it.
  // (The trimmed line can be empty when the delimiter is a tab: "\t" alone.)
  const std::string_view trimmed = io::ascii_trim_view(line);
  if (fields.size() > 1 && fields.back().empty() && !trimmed.empty() && trimmed.back() == delim)
    fields.pop_back();
  return true;
}

bool is_comment(std::string_view t) {
  return t.empty() || t[0] == '#' || t.substr(0, 2) == "//" || t[0] == '%';
}

// Strict number: the whole field, finite. With decimal_comma, ',' is the decimal separator.
bool parse_number(const std::string& field, bool decimal_comma, double& out) {
  if (field.empty()) return false;
  std::string s = field;
  if (decimal_comma) std::replace(s.begin(), s.end(), ',', '.');
  const char* b = s.c_str();
  char* e = nullptr;
  errno = 0;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  // strtod accepts "nan", "inf", hex floats: refuse anything but plain decimal notation.
  for (char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' ||
          c == 'e' || c == 'E'))
      return false;
  out = v;
  return true;
}

bool looks_numeric(const std::string& f, bool decimal_comma) {
  double v;
  return parse_number(f, decimal_comma, v);
}

// A unit in parentheses or brackets at the end of a header, or a whole units-row field.
bool split_unit(const std::string& header, std::string& name, std::string& unit) {
  const std::string h = io::ascii_trim(header);
  if (h.size() >= 2 && (h.back() == ')' || h.back() == ']')) {
    const char open = h.back() == ')' ? '(' : '[';
    const size_t p = h.rfind(open);
    if (p != std::string::npos) {
      name = io::ascii_trim(h.substr(0, p));
      unit = io::ascii_trim(h.substr(p + 1, h.size() - p - 2));
      return true;
    }
  }
  name = h;
  unit.clear();
  return false;
}

// A unit word as labs and pandas exports append it to a column name. Time: s, sec, ms, min;
// counts: counts, count, lsb; force: every unit force_unit_to_n knows.
bool is_unit_word(const std::string& u) {
  const std::string l = io::ascii_lower(u);
  return l == "s" || l == "sec" || l == "ms" || l == "min" || l == "counts" || l == "count" ||
         l == "lsb" || is_force_unit(l);
}

// A unit carried by the name itself, when no brackets give one: a snake-case suffix (`force_n`,
// `Load_kN`, `time_ms`), a camel-case suffix (`forceN`, `loadKgf`, `timeMs`) or a whole name that
// is an unambiguous force unit of two or more letters (`lbs`, `kgf`; a lone `N` could be a sample
// count and is not taken as one).
bool unit_from_name(const std::string& header, std::string& name, std::string& unit) {
  const std::string h = io::ascii_trim(header);
  const size_t us = h.find_last_of("_-");
  if (us != std::string::npos && us > 0 && us + 1 < h.size() && is_unit_word(h.substr(us + 1))) {
    name = io::ascii_trim(h.substr(0, us));
    unit = h.substr(us + 1);
    return !name.empty();
  }
  for (size_t i = h.size(); i-- > 1;) {
    const unsigned char c = static_cast<unsigned char>(h[i]),
                        p = static_cast<unsigned char>(h[i - 1]);
    if (std::isupper(c) && std::islower(p)) {
      if (is_unit_word(h.substr(i))) {
        name = h.substr(0, i);
        unit = h.substr(i);
        return true;
      }
      break;
    }
  }
  if (h.size() >= 2 && is_force_unit(h) && io::ascii_lower(h) != "mn") {
    name = h;
    unit = h;
    return true;
  }
  return false;
}

bool is_units_row(const std::vector<std::string>& f) {
  bool any = false;
  for (const auto& s : f) {
    if (s.empty()) continue;
    std::string n, u;
    if (!split_unit(s, n, u) || !n.empty()) return false;
    any = true;
  }
  return any;
}

struct Layout {
  char delim;
  bool decimal_comma;
  size_t header;  // index into lines
  bool units_row;
  size_t units;  // index of the units row when units_row
  size_t first_data;
};

size_t next_content(Lines& lines, size_t i) {
  while (lines.has(i) && is_comment(io::ascii_trim_view(lines[i].text))) ++i;
  return i;
}

// Finds the header: the first line that splits into ≥ 2 non-numeric fields with some delimiter and
// is followed (after an optional units row) by a numeric record with as many fields. Lines before
// it are preamble ("Results Table 1", instrument settings).
bool find_layout(Lines& lines, Layout& out) {
  const char delims[] = {'\t', ';', ','};
  std::vector<std::string> f, g;
  for (size_t i = next_content(lines, 0); lines.has(i); i = next_content(lines, i + 1)) {
    const std::string_view text = lines[i].text;
    for (char d : delims) {
      if (text.find(d) == std::string::npos) continue;
      if (!split_fields(text, d, f) || f.size() < 2) continue;
      const bool dc = d != ',';
      bool names = true;
      for (const auto& s : f)
        if (s.empty() || looks_numeric(s, dc)) names = false;
      if (!names) continue;
      size_t j = next_content(lines, i + 1);
      if (!lines.has(j)) continue;
      bool units = false;
      size_t u = 0;
      if (split_fields(lines[j].text, d, g) && is_units_row(g)) {
        units = true;
        u = j;
        j = next_content(lines, j + 1);
        if (!lines.has(j)) continue;
      }
      if (!split_fields(lines[j].text, d, g) || g.size() != f.size()) continue;
      if (!looks_numeric(g[0], dc)) continue;
      out = {d, dc, i, units, u, j};
      return true;
    }
  }
  return false;
}

std::string delim_name(char d) {
  return d == '\t' ? "tab" : d == ';' ? "';'" : "','";
}

}  // namespace

double force_unit_to_n(const std::string& unit) {
  const std::string u = io::ascii_lower(io::ascii_trim(unit));
  if (u == "n") return 1.0;
  if (u == "mn") return 1e-3;
  if (u == "kn") return 1e3;
  if (u == "gf" || u == "g") return 9.80665e-3;
  if (u == "kgf" || u == "kg") return 9.80665;
  if (u == "lbf" || u == "lb" || u == "lbs") return 4.4482216152605;
  throw std::invalid_argument("unknown force unit '" + unit +
                              "' (expected N, mN, kN, gf, kgf, lbf or lbs)");
}

bool is_force_unit(const std::string& u) {
  try {
    force_unit_to_n(u);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

double time_unit_to_s(const std::string& unit) {
  const std::string u = io::ascii_lower(io::ascii_trim(unit));
  if (u.empty() || u == "s" || u == "sec") return 1.0;
  if (u == "ms") return 1e-3;
  if (u == "min") return 60.0;
  throw std::invalid_argument("unknown time unit '" + unit + "' (expected s, ms or min)");
}

Table parse_table(const std::string& text, const std::string& source, const ParseOptions& opt) {
  Lines lines(text);
  Layout lay{};
  if (!find_layout(lines, lay))
    throw InputError(source, 0, "header",
                     "no header row found: expected a row of column names separated by ',', ';' "
                     "or tab, followed by numeric rows with as many fields");
  Table t;
  t.source = source;
  t.delimiter = lay.delim;
  t.decimal_comma = lay.decimal_comma;
  t.header_line = lines[lay.header].number;
  std::vector<std::string> f;
  split_fields(lines[lay.header].text, lay.delim, f);
  std::vector<std::string> unit_fields;
  if (lay.units_row) split_fields(lines[lay.units].text, lay.delim, unit_fields);
  for (size_t c = 0; c < f.size(); ++c) {
    TableColumn col;
    col.header = f[c];
    if (!split_unit(f[c], col.name, col.unit))
      col.unit_from_name = unit_from_name(f[c], col.name, col.unit);
    if (lay.units_row && c < unit_fields.size() && !unit_fields[c].empty()) {
      std::string n, u;
      split_unit(unit_fields[c], n, u);
      // A unit read from the name is a guess; an explicit units row overrides it.
      if (col.unit_from_name) {
        col.name = io::ascii_trim(f[c]);
        col.unit.clear();
        col.unit_from_name = false;
      }
      if (!col.unit.empty() && io::ascii_lower(col.unit) != io::ascii_lower(u))
        throw InputError(source, lines[lay.units].number, col.name,
                         "units row says '" + u + "' but the header says '" + col.unit + "'");
      col.unit = u;
    }
    for (const auto& other : t.columns)
      if (io::ascii_lower(other.name) == io::ascii_lower(col.name))
        throw InputError(source, t.header_line, col.name, "duplicate column name");
    t.columns.push_back(col);
  }
  t.values.assign(t.columns.size(), {});
  // At most one row a remaining line: reserved once, so the columns never grow by reallocation
  // (which briefly holds twice a column).
  const size_t most_rows = lines.remaining_newlines() + 2;  // + the kept first data row, the last
  for (auto& v : t.values) v.reserve(most_rows);
  t.lines.reserve(most_rows);
  lines.rewind_to(lay.first_data);
  for (Line l; lines.next(l);) {
    if (is_comment(io::ascii_trim_view(l.text))) continue;
    // A malformed line is refused (default) or, with skip_bad_lines, recorded and skipped.
    auto bad = [&](const std::string& key, const std::string& msg) {
      if (!opt.skip_bad_lines)
        throw InputError(source, l.number, key, msg + " (--skip-bad-lines skips such lines)");
      if (t.skipped_lines.empty())
        t.first_skip_reason = "line " + std::to_string(l.number) + ": " +
                              (key.empty() ? "" : "'" + key + "': ") + msg;
      t.skipped_lines.push_back(l.number);
    };
    if (!split_fields(l.text, lay.delim, f)) {
      bad("", "unterminated quote");
      continue;
    }
    if (f.size() != t.columns.size()) {
      bad("", "expected " + std::to_string(t.columns.size()) + " fields separated by " +
                  delim_name(lay.delim) + " (as in the header on line " +
                  std::to_string(t.header_line) + "), found " + std::to_string(f.size()));
      continue;
    }
    std::vector<double> row(f.size());
    bool ok = true;
    for (size_t c = 0; c < f.size() && ok; ++c) {
      if (f[c].empty()) {
        bad(t.columns[c].name, "empty value (expected a number)");
        ok = false;
      } else if (!parse_number(f[c], lay.decimal_comma, row[c])) {
        bad(t.columns[c].name,
            "'" + f[c] + "' is not a number" +
                (lay.decimal_comma ? " (decimal comma expected with this separator)" : ""));
        ok = false;
      }
    }
    if (!ok) continue;
    for (size_t c = 0; c < f.size(); ++c) t.values[c].push_back(row[c]);
    t.lines.push_back(l.number);
  }
  // find_layout guarantees at least one data row after the header.
  return t;
}

Table read_table(const std::string& path, const ParseOptions& opt) {
  // A regular file is read at its size in one piece: io::read_file's string stream holds up to
  // three copies of a large log while it grows. Anything else (a pipe, a folder, an unreadable
  // path, a file that changed size meanwhile) goes through io::read_file, which names the error.
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    if (!ec && in) {
      std::string text(static_cast<size_t>(size), '\0');
      if (in.read(text.data(), static_cast<std::streamsize>(size)) &&
          in.peek() == std::char_traits<char>::eof())
        return parse_table(text, path, opt);
    }
  }
  return parse_table(io::read_file(path), path, opt);
}

std::string skipped_lines_summary(const Table& t) {
  if (t.skipped_lines.empty()) return "";
  const size_t n = t.skipped_lines.size();
  std::string s = "skipped " + std::to_string(n) + " malformed line" + (n == 1 ? "" : "s") + " (";
  for (size_t i = 0; i < std::min<size_t>(n, 10); ++i)
    s += (i ? ", " : "") + std::to_string(t.skipped_lines[i]);
  if (n > 10) s += ", …";
  return s + "); first: " + t.first_skip_reason;
}

}  // namespace foldhand::calibrate
