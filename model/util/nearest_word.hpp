#pragma once
// The "did you mean" hints of every input error: Levenshtein distance, the nearest candidate
// ("" when there is none), a comma-joined list. In util (the core library) because the hand's
// validation (core) and the YAML readers (io) both word their errors with them.
#include <cstddef>
#include <string>
#include <vector>

namespace foldhand::model::inline util {

std::size_t edit_distance(const std::string& a, const std::string& b);
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);
std::string join_list(const std::vector<std::string>& v);

}  // namespace foldhand::model::inline util
