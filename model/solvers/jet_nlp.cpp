// solve_jet_nlp_erased: Ipopt through the module libfoldhand_ipopt.so (jet_nlp_ipopt.cpp),
// loaded on the first call. Looked for where the build put it (FOLDHAND_IPOPT_MODULE, an
// absolute path), then beside the running executable and one folder up (an executable in
// build/, build/tests/ or build/bench/).
#include <dlfcn.h>

#include <mutex>
#include <stdexcept>
#include <string>

#include "model/solvers/jet_nlp.hpp"
#include "model/solvers/jet_nlp_module.hpp"
#include "model/util/executable_dir.hpp"

namespace foldhand::model::inline solvers {
namespace {

JetNlpModuleEntry load_entry() {
  const std::string name = "libfoldhand_ipopt.so";
  const std::string dir = executable_dir();
  std::string tried;
  for (const std::string& path :
       {std::string(FOLDHAND_IPOPT_MODULE), dir + "/" + name, dir + "/../" + name}) {
    if (void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      if (void* f = dlsym(handle, kJetNlpModuleEntry))
        return reinterpret_cast<JetNlpModuleEntry>(f);
      tried += "\n  " + path + ": no " + kJetNlpModuleEntry;
    } else {
      tried += "\n  " + path + ": " + dlerror();
    }
  }
  throw std::runtime_error("cannot load the Ipopt module " + name +
                           " (built beside foldhand: cmake --build build); tried:" + tried);
}

}  // namespace

JetNlpResult solve_jet_nlp_erased(const JetNlpCallbacks& cb, const JetNlpBounds& bounds,
                                  const std::vector<double>& start, const JetNlpOptions& options) {
  static std::once_flag once;
  static JetNlpModuleEntry entry = nullptr;
  static std::string load_error;
  std::call_once(once, [] {
    try {
      entry = load_entry();
    } catch (const std::exception& e) {
      load_error = e.what();
    }
  });
  if (!entry) throw std::runtime_error(load_error);
  JetNlpResult result;
  std::string error;
  if (entry(&cb, &bounds, &start, &options, &result, &error) != 0) throw std::runtime_error(error);
  return result;
}

}  // namespace foldhand::model::inline solvers
