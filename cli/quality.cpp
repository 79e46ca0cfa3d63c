// `foldhand quality`: grasp quality of a contact set a user measured or planned — SSV, VM,
// isotropy, Ferrari–Canny ε and force closure (what SynGrasp's quality functions give), from a CSV
// of contact points (model/grasp/contact_csv.hpp). The grasp matrix is built in metres (Eq. 6).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/command.hpp"
#include "model/grasp/contact_csv.hpp"
#include "model/grasp/grasp_instance_quality.hpp"
#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/sha256.hpp"
#include "model/io/text_format.hpp"
#include "model/io/version.hpp"

namespace {

namespace grasp = foldhand::model::grasp;

struct Options {
  std::string contacts_file;
  std::string center;  // "X,Y,Z" in metres; empty: contact centroid
  double mu = grasp::kDefaultFrictionCoefficient;
  int cone_edges = 8;
  double torque_length_m = 0;
  bool json = false;
  std::string out_file;
};

Eigen::Vector3d parse_center(const std::string& text) {
  Eigen::Vector3d c;
  std::stringstream ss(text);
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    if (i >= 3) break;
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && (item[used] == ' ' || item[used] == '\t')) ++used;
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw foldhand::InputError(
          "<command line>", 0, "--center",
          "expected three finite numbers X,Y,Z in metres, got '" + text + "'");
    c(i++) = v;
  }
  if (i != 3 || std::getline(ss, item))
    throw foldhand::InputError("<command line>", 0, "--center",
                               "expected three finite numbers X,Y,Z in metres, got '" + text + "'");
  return c;
}

std::string fmt(double x) {
  return foldhand::io::fmt("%.6g", x);
}

void run(const Options& o) {
  using namespace foldhand;
  if (!(o.mu >= 0) || !std::isfinite(o.mu))
    throw InputError("<command line>", 0, "--mu", "expected a friction coefficient >= 0");
  const std::string text = io::read_file(o.contacts_file);
  const grasp::ContactSet contacts = grasp::parse_contacts_csv(text, o.contacts_file);
  const bool given_center = !o.center.empty();
  const Eigen::Vector3d center =
      given_center ? parse_center(o.center) : grasp::contact_centroid(contacts);

  grasp::GraspQualityOptions opt;
  opt.wrench.mu = o.mu;
  opt.wrench.cone_edges = o.cone_edges;
  opt.wrench.torque_length_m = o.torque_length_m;
  const grasp::GraspQuality q = grasp::evaluate_grasp_quality(contacts, center, opt);

  std::string out;
  if (o.json) {
    nlohmann::ordered_json j;
    j["version"] = kVersion;
    j["contacts_file"] = o.contacts_file;
    j["contacts_sha256"] = io::sha256_hex(text);
    j["contacts"] = contacts.size();
    j["center_m"] = {center.x(), center.y(), center.z()};
    j["center_source"] = given_center ? "given" : "contact centroid";
    j["mu"] = o.mu;
    j["cone_edges"] = o.cone_edges;
    j["torque_length_m"] = q.torque_length_m;
    j["units"] =
        "grasp matrix in metres (ssv, vm, singular values); epsilon in N with torques divided "
        "by torque_length_m, unit normal force per contact (L1 grasp wrench space)";
    j["ssv"] = q.ssv;
    j["vm"] = q.vm;
    j["isotropy"] = q.isotropy;
    j["singular_values"] = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) j["singular_values"].push_back(q.singular_values(i));
    j["epsilon"] = q.epsilon;
    j["force_closure"] = q.force_closure;
    j["wrench_hull"] = grasp::to_string(q.hull_status);
    out = j.dump(2) + "\n";
  } else {
    std::ostringstream s;
    s << "foldhand " << kVersion << " grasp quality of " << contacts.size() << " contact"
      << (contacts.size() == 1 ? "" : "s") << " from " << o.contacts_file << "\n";
    s << "  centre o        " << fmt(center.x()) << ", " << fmt(center.y()) << ", "
      << fmt(center.z()) << " m (" << (given_center ? "given" : "contact centroid") << ")\n";
    s << "  grasp matrix G  6 x " << 3 * contacts.size() << ", in metres (Eq. 6)\n";
    s << "  singular values";
    for (int i = 0; i < 6; ++i) s << " " << fmt(q.singular_values(i));
    s << "\n";
    s << "  SSV  sigma_min  " << fmt(q.ssv) << "\n";
    s << "  VM   prod sigma " << fmt(q.vm) << "\n";
    s << "  isotropy        " << fmt(q.isotropy) << "\n";
    s << "  force closure   " << (q.force_closure ? "yes" : "no") << " (mu " << fmt(o.mu) << ", "
      << o.cone_edges << "-edge cones, wrench hull " << grasp::to_string(q.hull_status) << ")\n";
    s << "  epsilon         " << fmt(q.epsilon) << " N (torque / " << fmt(q.torque_length_m)
      << " m, unit normal force per contact)\n";
    out = s.str();
  }
  foldhand::cli::emit(out, o.out_file);
}

foldhand::cli::Command reg("quality", 320, [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand(
      "quality",
      "Grasp quality (SSV, VM, isotropy, Ferrari-Canny epsilon, force closure) of a contact set");
  c->add_option("--contacts", o->contacts_file,
                "CSV with header x_m,y_m,z_m,nx,ny,nz (metres; normals point into the object)")
      ->required();
  c->add_option("--center", o->center,
                "Object centre X,Y,Z in metres; default: the contact centroid");
  c->add_option("--mu", o->mu, "Coulomb friction coefficient (default 0.5, silicone skin)");
  c->add_option("--edges", o->cone_edges, "Edges of the linearised friction cone")
      ->check(CLI::Range(3, 64));
  c->add_option("--torque-length", o->torque_length_m,
                "Length (m) dividing torques in the wrench space; default: the largest contact "
                "distance from the centre")
      ->check(CLI::PositiveNumber);
  c->add_flag("--json", o->json, "Print JSON instead of text");
  c->add_option("--out", o->out_file,
                "Write the report to this file (atomically) instead of stdout");
  c->callback([o] { run(*o); });
});

}  // namespace
