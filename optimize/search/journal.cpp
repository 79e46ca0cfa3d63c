// JSON-lines journal of an optimisation run (see journal.hpp). Doubles are written by
// nlohmann::json with 17 significant digits, which reads back to the identical double.
#include "optimize/search/journal.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "model/io/input_error.hpp"

namespace foldhand::optimize {
namespace {

using Json = nlohmann::json;

Json to_json(const Evaluation& e) {
  Json c = Json::array();
  for (const auto& v : e.constraints) c.push_back({v.name, v.g, v.value, v.limit, v.unit});
  return {
      {"index", e.index}, {"phase", e.phase},         {"seed", e.seed},
      {"x", e.x},         {"objective", e.objective}, {"metrics", e.metrics},
      {"constraints", c}, {"feasible", e.feasible},   {"metrics_evaluated", e.metrics_evaluated},
      {"error", e.error}, {"seconds", e.seconds}};
}

// An entry that is JSON but not an evaluation the journal could have written.
struct BadEntry : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An integer of T's range: nlohmann's get<int> casts a float such as 1e10 (undefined behaviour)
// and wraps a larger integer silently.
template <class T>
T integer(const Json& v, const char* key) {
  if (v.is_number_unsigned() && v.get<uint64_t>() <= uint64_t{std::numeric_limits<T>::max()})
    return static_cast<T>(v.get<uint64_t>());
  if (v.is_number_integer() && !v.is_number_unsigned() &&
      v.get<int64_t>() >= int64_t{std::numeric_limits<T>::min()} &&
      (v.get<int64_t>() < 0 ||
       static_cast<uint64_t>(v.get<int64_t>()) <= uint64_t{std::numeric_limits<T>::max()}))
    return static_cast<T>(v.get<int64_t>());
  throw BadEntry(std::string("'") + key + "' is not an integer in range");
}

// A finite number (the journal writes no other; 1e999 reads as infinity).
double finite(const Json& v, const char* key) {
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw BadEntry(std::string("'") + key + "' is not a finite number");
  return d;
}
std::vector<double> finite_list(const Json& v, const char* key) {
  std::vector<double> out;
  for (const auto& x : v.get<std::vector<Json>>()) out.push_back(finite(x, key));
  return out;
}

Evaluation from_json(const Json& j) {
  Evaluation e;
  e.index = integer<int>(j.at("index"), "index");
  e.phase = j.at("phase").get<std::string>();
  e.seed = integer<uint64_t>(j.at("seed"), "seed");
  e.x = finite_list(j.at("x"), "x");
  e.objective = finite(j.at("objective"), "objective");
  e.metrics = finite_list(j.at("metrics"), "metrics");
  for (const auto& c : j.at("constraints"))
    e.constraints.push_back({c.at(0).get<std::string>(), finite(c.at(1), "constraints"),
                             finite(c.at(2), "constraints"), finite(c.at(3), "constraints"),
                             c.at(4).get<std::string>()});
  e.feasible = j.at("feasible").get<bool>();
  e.metrics_evaluated = j.at("metrics_evaluated").get<bool>();
  e.error = j.at("error").get<std::string>();
  e.seconds = finite(j.at("seconds"), "seconds");
  return e;
}

}  // namespace

Journal::Journal(const std::string& path, const JournalHeader& header, bool resume) : path_(path) {
  const Json head = {{"foldhand_optimize_journal", 1},
                     {"spec_sha256", header.spec_sha256},
                     {"hand_sha256", header.hand_sha256},
                     {"version", header.version}};
  const bool exists = std::filesystem::exists(path) && std::filesystem::file_size(path) > 0;
  if (exists && !resume)
    throw InputError(path, 0, "",
                     "a journal exists here already: pass --resume to continue that run, or "
                     "choose another --out");
  if (exists) {
    std::ifstream in(path);
    std::string line;
    int n = 0;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    for (size_t i = 0; i < lines.size(); ++i) {
      ++n;
      Json j;
      try {
        j = Json::parse(lines[i]);
      } catch (const Json::exception&) {
        if (i + 1 == lines.size()) break;  // torn last line: the run stopped mid-write
        throw InputError(path, n, "", "not a journal line (corrupt journal)");
      }
      if (i == 0) {
        for (const char* k : {"spec_sha256", "hand_sha256"}) {
          if (!j.contains(k) || j[k] != head[k])
            throw InputError(path, 1, k,
                             "the journal belongs to another run (its spec or hand differs): "
                             "refusing to mix; use another --out");
        }
        continue;
      }
      try {
        recorded_.push_back(from_json(j));
      } catch (const std::exception& e) {  // Json::exception or BadEntry
        if (i + 1 == lines.size()) break;
        throw InputError(path, n, "", std::string("not a journal entry: ") + e.what());
      }
    }
    // Rewrite without a torn tail so appends start on a fresh line.
    std::ofstream rewrite(path, std::ios::trunc);
    rewrite << head.dump() << "\n";
    for (const auto& e : recorded_) rewrite << to_json(e).dump() << "\n";
  } else {
    std::ofstream fresh(path, std::ios::trunc);
    if (!fresh) throw InputError(path, 0, "", "cannot write the journal");
    fresh << head.dump() << "\n";
  }
  out_.open(path, std::ios::app);
  if (!out_) throw InputError(path, 0, "", "cannot append to the journal");
}

void Journal::append(const Evaluation& e) {
  out_ << to_json(e).dump() << "\n";
  out_.flush();
}

}  // namespace foldhand::optimize
