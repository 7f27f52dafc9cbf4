#include "model_file.hpp"

#include <dlfcn.h>

#include <mutex>
#include <system_error>

#include "pois/params.hpp"

namespace pois::mujoco_plugin {

namespace {

// MuJoCo's default warning handler prints and appends to MUJOCO_LOG.TXT in the current
// directory. The tasks read mjData::warning instead (an unstable step ends the episode).
void quiet_warning(const char*) {}

void install_warning_handler() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = quiet_warning; });
}

}  // namespace

std::filesystem::path shipped_model_directory() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&shipped_model_directory), &info) == 0 || !info.dli_fname)
    return "mujoco";
  std::error_code ec;
  std::filesystem::path self = std::filesystem::canonical(info.dli_fname, ec);
  if (ec) self = info.dli_fname;
  return self.parent_path() / "mujoco";
}

std::filesystem::path model_path(const std::string& name) {
  if (name.find('/') == std::string::npos) return shipped_model_directory() / name;
  return std::filesystem::path(name);
}

std::shared_ptr<mjModel> load_model(const std::string& name, const std::string& param) {
  install_warning_handler();
  if (name.empty()) throw ParamError(param, "names no MJCF file");
  const std::filesystem::path path = model_path(name);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ParamError(param, "MJCF file " + path.string() + " does not exist" +
                                (name.find('/') == std::string::npos
                                     ? " (a name without '/' is a model shipped beside the plugin; write "
                                       "./" +
                                           name + " for a file in the current directory)"
                                     : ""));
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw ParamError(param, "MuJoCo cannot load " + path.string() + ": " + error);
  return std::shared_ptr<mjModel>(m, [](mjModel* p) { mj_deleteModel(p); });
}

int object_id(const mjModel& m, mjtObj type, const std::string& name, const std::string& param) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0)
    throw ParamError(param,
                     "the model has no " + std::string(mju_type2Str(type)) + " named \"" + name + "\"");
  return id;
}

}  // namespace pois::mujoco_plugin
