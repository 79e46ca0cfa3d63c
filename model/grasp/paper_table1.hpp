#pragma once
// Table I of the paper (MSSV, MVM, η for five configurations, without (U) and with (F) the
// folding palm), kept as published for side-by-side comparison, and the trends the paper states.
#include <array>
#include <vector>

namespace foldhand::model::grasp {

struct PaperTable1Row {
  std::vector<int> config;  // 1-based finger numbers
  double mssv_u, mvm_u, eta_u;
  double mssv_f, mvm_f, eta_f;
};

inline const std::vector<PaperTable1Row>& paper_table1() {
  static const std::vector<PaperTable1Row> rows = {
      {{1, 2, 3, 4, 5}, 0.0597, 0.0144, 0.3706, 0.0773, 0.0268, 0.7412},
      {{1, 2, 3, 4}, 0.0501, 0.0072, 0.3447, 0.0631, 0.0119, 0.8154},
      {{1, 2, 4}, 0.0403, 0.0030, 0.3187, 0.0488, 0.0048, 0.7783},
      {{1, 2, 3}, 0.0343, 0.0022, 0.2817, 0.0407, 0.0027, 0.4818},
      {{1, 5}, 0.0249, 0.0008, 0.2928, 0.0245, 0.0015, 0.5559},
  };
  return rows;
}

}  // namespace foldhand::model::grasp
