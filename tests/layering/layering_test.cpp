// The model's libraries by dependency (CMakeLists.txt, "the model, as libraries by dependency";
// issue 17): every #include of every file under model/ is checked against the table CMake wrote
// (model_libraries.txt: the library of each file, the targets each library links), and this
// program is linked against foldhand_core alone — so the core's kinematics, statics, palm
// geometry and grasp metrics run without a YAML reader, a solver or a plotter.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "model/grasp/grasp_quality.hpp"
#include "model/hand/default_hand.hpp"
#include "model/hand/hand_parameter.hpp"
#include "model/hand/hand_validate.hpp"
#include "model/kinematics/analytic_jacobian.hpp"
#include "model/kinematics/finger_chain.hpp"
#include "model/kinematics/forward_kinematics.hpp"
#include "model/kinematics/jacobian.hpp"
#include "model/palm/palm_geometry.hpp"

namespace {

namespace fs = std::filesystem;

struct Manifest {
  std::map<std::string, std::string> library_of;               // model/x/y.hpp → core
  std::map<std::string, std::vector<std::string>> depends_on;  // core → [Eigen3::Eigen, …]
};

Manifest read_manifest() {
  const fs::path path = fs::path(FOLDHAND_BINARY_DIR) / "model_libraries.txt";
  std::ifstream in(path);
  if (!in) ADD_FAILURE() << "cannot read " << path;
  Manifest m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string kind, lib;
    words >> kind >> lib;
    if (kind == "file") {
      std::string file;
      words >> file;
      m.library_of[file] = lib;
    } else if (kind == "library") {
      std::vector<std::string>& deps = m.depends_on[lib];
      for (std::string d; words >> d;) deps.push_back(d);
    }
  }
  return m;
}

// The model libraries `lib` may use: itself and what it links, transitively.
std::set<std::string> closure(const Manifest& m, const std::string& lib) {
  std::set<std::string> seen{lib};
  std::vector<std::string> todo{lib};
  while (!todo.empty()) {
    const std::string l = todo.back();
    todo.pop_back();
    const auto it = m.depends_on.find(l);
    if (it == m.depends_on.end()) continue;
    for (const std::string& d : it->second) {
      if (d.rfind("foldhand_", 0) != 0) continue;
      const std::string dep = d.substr(9);
      if (seen.insert(dep).second) todo.push_back(dep);
    }
  }
  return seen;
}

// The external targets `lib` links (directly or through the model libraries below it).
std::set<std::string> external_targets(const Manifest& m, const std::string& lib) {
  std::set<std::string> out;
  for (const std::string& l : closure(m, lib))
    for (const std::string& d : m.depends_on.at(l))
      if (d.rfind("foldhand_", 0) != 0) out.insert(d);
  return out;
}

// Which target an external header comes from ("" for the C++ and POSIX system headers).
struct HeaderOrigin {
  std::string prefix;
  std::string target;
};
const std::vector<HeaderOrigin> kHeaderOrigins = {
    {"Eigen/", "Eigen3::Eigen"},  {"unsupported/Eigen/", "Eigen3::Eigen"},
    {"ceres/", "Ceres::ceres"},   {"glog/", "Ceres::ceres"},
    {"Ip", "PkgConfig::IPOPT"},   {"coin/", "PkgConfig::IPOPT"},
    {"libqhull_r/", "qhull_r_c"}, {"boost/", "Boost::headers"},
    {"yaml-cpp/", "yaml-cpp"},    {"nlohmann/", "nlohmann_json::nlohmann_json"},
};
// Ceres' Jet is header-only (jet.h, jet_fwd.h and what they include need no Ceres library), so the
// core may use it while it links no Ceres.
const std::set<std::string> kHeaderOnlyCeres = {"ceres/jet.h", "ceres/jet_fwd.h"};

bool is_system_header(const std::string& h) {
  if (h.find('/') == std::string::npos) return true;  // <vector>, <cmath>, <unistd.h>, <spawn.h>
  return h.rfind("sys/", 0) == 0;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Layering, EveryModelFileIsInOneLibraryAndTheTableIsWhole) {
  const Manifest m = read_manifest();
  for (const char* lib : {"core", "solvers", "io", "plot", "export"})
    EXPECT_TRUE(m.depends_on.count(lib)) << "no library " << lib << " in model_libraries.txt";
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(FOLDHAND_SOURCE_DIR) / "model")) {
    const std::string ext = e.path().extension().string();
    if (ext != ".cpp" && ext != ".hpp") continue;
    ++files;
    const std::string rel = fs::relative(e.path(), FOLDHAND_SOURCE_DIR).generic_string();
    EXPECT_TRUE(m.library_of.count(rel)) << rel << " is in no model library (re-run cmake)";
  }
  EXPECT_EQ(files, m.library_of.size());
  EXPECT_GT(files, 100u);
}

TEST(Layering, EveryIncludeOfTheModelIsOfItsOwnLibraryOrOneBelow) {
  const Manifest m = read_manifest();
  const std::regex include_re(R"re(^\s*#\s*include\s*([<"])([^>"]+)[>"])re");
  std::size_t checked = 0;
  for (const auto& [file, lib] : m.library_of) {
    const std::set<std::string> allowed_libs = closure(m, lib);
    const std::set<std::string> allowed_targets = external_targets(m, lib);
    std::istringstream text(read_text(fs::path(FOLDHAND_SOURCE_DIR) / file));
    std::string line;
    int line_no = 0;
    while (std::getline(text, line)) {
      ++line_no;
      std::smatch match;
      if (!std::regex_search(line, match, include_re)) continue;
      const std::string header = match[2];
      const std::string where = file + ":" + std::to_string(line_no) + " (" + lib + ")";
      ++checked;
      if (match[1] == "\"") {
        if (header.rfind("model/", 0) != 0) {
          ADD_FAILURE() << where << ": \"" << header << "\" is not a model/ path";
          continue;
        }
        const auto owner = m.library_of.find(header);
        if (owner == m.library_of.end()) {
          ADD_FAILURE() << where << ": includes " << header << ", which does not exist";
          continue;
        }
        EXPECT_TRUE(allowed_libs.count(owner->second))
            << where << ": includes " << header << " of the " << owner->second << " library, which "
            << lib << " does not link";
        continue;
      }
      if (is_system_header(header)) continue;
      if (kHeaderOnlyCeres.count(header)) continue;
      std::string target;
      for (const HeaderOrigin& o : kHeaderOrigins)
        if (header.rfind(o.prefix, 0) == 0) target = o.target;
      if (target.empty()) {
        ADD_FAILURE() << where << ": <" << header
                      << "> comes from no library this test knows (add it to kHeaderOrigins)";
        continue;
      }
      EXPECT_TRUE(allowed_targets.count(target)) << where << ": <" << header << "> needs " << target
                                                 << ", which " << lib << " does not link";
    }
  }
  EXPECT_GT(checked, 500u);
}

TEST(Layering, TheCoreLibraryLinksOnlyEigen) {
  const Manifest m = read_manifest();
  EXPECT_EQ(external_targets(m, "core"), std::set<std::string>{"Eigen3::Eigen"});
  EXPECT_EQ(closure(m, "core"), std::set<std::string>{"core"});
}

// This executable links foldhand_core and nothing else of the model (tests/CMakeLists.txt): what
// follows builds and runs only if the core needs no other library.
TEST(Layering, TheCoreAloneComputesKinematicsJacobiansPalmAndGraspMetrics) {
  using namespace foldhand::model;
  Hand hand = default_hand();
  validate_hand(hand, "<default>");
  const double d = get_hand_parameter(hand, "fingers[1].phalanges[0].length_mm");
  EXPECT_GT(d, 0);
  hand = set_hand_parameters(hand, {{"fingers[1].phalanges[0].length_mm", d + 1}});
  EXPECT_DOUBLE_EQ(get_hand_parameter(hand, "fingers[1].phalanges[0].length_mm"), d + 1);

  const FingerChain chain = make_finger_chain(hand, 1);
  std::vector<double> q(static_cast<std::size_t>(chain.dofs()), 0.3);
  const Vec3<double> tip = fingertip_position(chain, q.data());
  // The analytic Jacobian against the Jet one (two methods, one chain).
  const PointJacobian analytic = fingertip_jacobian_analytic(chain, q.data());
  const PointJacobian jet = fingertip_jacobian(chain, q.data());
  EXPECT_GT(tip.norm(), 0.05);
  EXPECT_GT(jet.norm(), 0.01);
  EXPECT_LT((analytic - jet).cwiseAbs().maxCoeff(), 1e-12);

  const PalmGeometry palm = make_palm_geometry(hand);
  EXPECT_FALSE(palm.moving.empty());

  grasp::ContactSet contacts;
  for (int f = 0; f < static_cast<int>(hand.fingers.size()); ++f) {
    const FingerChain c = make_finger_chain(hand, f);
    std::vector<double> qf(static_cast<std::size_t>(c.dofs()), 0.5);
    contacts.push_back({fingertip_position(c, qf.data()), Eigen::Vector3d::UnitZ()});
  }
  const grasp::GraspMatrixMetrics metrics =
      grasp::grasp_matrix_metrics(contacts, grasp::contact_centroid(contacts));
  EXPECT_GT(metrics.vm, 0);
  EXPECT_GE(metrics.ssv, 0);
}

}  // namespace
