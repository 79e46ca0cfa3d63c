// The benchmark's objects: the paper's four and the strict YAML reader (grasp_benchmark.hpp).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

#include "model/io/atomic_file.hpp"
#include "model/io/input_error.hpp"
#include "model/io/utf8.hpp"
#include "model/io/yaml_map.hpp"
#include "studies/benchmark/grasp_benchmark.hpp"

namespace foldhand::studies::benchmark {
namespace {

int line_of(const YAML::Node& n) {
  return n.Mark().line + 1;
}

// A plain YAML number (io::yaml_number: quoted, non-finite and malformed numbers refused), then
// the object's range.
double positive_number(const YAML::Node& n, const std::string& file, const std::string& key,
                       double max_value, const char* unit) {
  const double v = io::yaml_number(n, file, line_of(n), key, unit);
  if (!(v > 0) || v > max_value)
    throw InputError(file, line_of(n), key,
                     "expected a number > 0 and ≤ " + std::to_string(static_cast<int>(max_value)) +
                         " " + unit + ", got '" + n.Scalar() + "'");
  return v;
}

}  // namespace

const char* shape_name(BenchmarkObject::Shape s) {
  switch (s) {
    case BenchmarkObject::Shape::kBox:
      return "box";
    case BenchmarkObject::Shape::kSphere:
      return "sphere";
    case BenchmarkObject::Shape::kCylinder:
      return "cylinder";
  }
  return "?";
}

std::vector<BenchmarkObject> paper_objects() {
  using S = BenchmarkObject::Shape;
  return {
      {"cube", S::kBox, 0.050, 0, 0.014, "Fig. 6 / Table II: 50 mm, 14 g"},
      {"apple", S::kSphere, 0.075, 0, 0.024, "Fig. 6 / Table II: 75 mm, 24 g (a sphere)"},
      {"sphere", S::kSphere, 0.100, 0, 0.100, "Fig. 6 / Table II: 100 mm, 100 g"},
      // [E] The paper gives 160 mm and 243 g only. A 160 mm bottle of that mass (≈ 330 ml
      // with some water, Sec. IV.A) is about 65 mm across; the water's sloshing is not simulated
      // (a rigid body with its centre of mass at the middle).
      {"bottle", S::kCylinder, 0.065, 0.160, 0.243,
       "Fig. 6 / Table II: 160 mm, 243 g; diameter 65 mm [E]; rigid, water not simulated"},
  };
}

std::vector<BenchmarkObject> parse_objects_yaml(const std::string& text, const std::string& file) {
  const YAML::Node root = io::load_yaml(text, file);
  if (!root.IsMap())
    throw InputError(file, root ? line_of(root) : 0, "objects",
                     "expected a mapping with the key 'objects' (a list of objects)");
  const io::YamlMap top(root, file, "", {"objects"});
  const YAML::Node list = root["objects"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw InputError(file, list ? line_of(list) : 1, "objects",
                     "expected a non-empty list of objects");
  std::vector<BenchmarkObject> out;
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node o = list[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    if (!o.IsMap())
      throw InputError(file, line_of(o), at,
                       "expected a mapping with name, shape, size_mm, mass_g (length_mm for a "
                       "cylinder)");
    const io::YamlMap keys(o, file, at,
                           {"name", "shape", "size_mm", "length_mm", "mass_g", "note"});
    auto need = [&](const char* k) {
      if (!o[k]) throw InputError(file, line_of(o), at + "." + k, "missing");
      return o[k];
    };
    BenchmarkObject b;
    const YAML::Node name = need("name");
    b.name = name.IsScalar() ? name.Scalar() : "";
    bool ident = !b.name.empty();
    for (char c : b.name)
      ident = ident && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ident)
      throw InputError(file, line_of(name), at + ".name",
                       "expected a name of letters, digits and '_' (it names output files), got '" +
                           b.name + "'");
    if (!names.insert(b.name).second)
      throw InputError(file, line_of(name), at + ".name", "object '" + b.name + "' listed twice");
    const YAML::Node shape = need("shape");
    const std::string s = shape.IsScalar() ? shape.Scalar() : "";
    if (s == "box")
      b.shape = BenchmarkObject::Shape::kBox;
    else if (s == "sphere")
      b.shape = BenchmarkObject::Shape::kSphere;
    else if (s == "cylinder")
      b.shape = BenchmarkObject::Shape::kCylinder;
    else
      throw InputError(file, line_of(shape), at + ".shape",
                       "expected box, sphere or cylinder, got '" + s + "'");
    // Bounds: what a hand of this kind could hold at all (a 500 mm, 5 kg object is a typo).
    b.size_m = positive_number(need("size_mm"), file, at + ".size_mm", 500, "mm") * 1e-3;
    if (b.shape == BenchmarkObject::Shape::kCylinder)
      b.length_m = positive_number(need("length_mm"), file, at + ".length_mm", 500, "mm") * 1e-3;
    else if (o["length_mm"])
      throw InputError(file, line_of(o["length_mm"]), at + ".length_mm",
                       "only a cylinder has a length (a " + s + " is given by size_mm)");
    b.mass_kg = positive_number(need("mass_g"), file, at + ".mass_g", 5000, "g") * 1e-3;
    if (o["note"]) {
      if (!o["note"].IsScalar())
        throw InputError(file, line_of(o["note"]), at + ".note", "expected text");
      b.note = o["note"].Scalar();
      // The note reaches table2.md and the JSON report: well-formed UTF-8, no control bytes.
      io::require_utf8_text(b.note, file, line_of(o["note"]), at + ".note");
    }
    out.push_back(b);
  }
  return out;
}

std::vector<BenchmarkObject> read_objects_file(const std::string& path) {
  return parse_objects_yaml(io::read_file(path), path);
}

}  // namespace foldhand::studies::benchmark
