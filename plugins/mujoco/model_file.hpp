// Loading MJCF files: the models shipped beside the plugin (lib/pois/mujoco/) or any file a
// manifest names, with MuJoCo's own message (and line) when one does not load.
#pragma once

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>

#include "pois/params.hpp"

namespace pois::mujoco_plugin {

// One per component instance, shared read-only by its lanes.
using ModelPtr = std::shared_ptr<const mjModel>;

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
// One per lane.
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The folder of shipped models: "mujoco" beside the library (or executable) holding this code.
std::filesystem::path shipped_model_directory();

// A name without '/' is a shipped model ("swimmer.xml"); anything else is a path, relative
// to the current directory unless absolute.
std::filesystem::path model_path(const std::string& name);

// Loads `name` (see model_path). Throws pois::ParamError for parameter `param` with
// MuJoCo's message when the file is missing or does not compile.
std::shared_ptr<mjModel> load_model(const std::string& name, const std::string& param = "model");

// load_model(params.string("model")).
inline std::shared_ptr<mjModel> load_model_file(const Params& params) {
  return load_model(params.string("model"));
}

// The id of a named object of `type`, or ParamError naming `param` when the model has none.
int object_id(const mjModel& m, mjtObj type, const std::string& name, const std::string& param);

}  // namespace pois::mujoco_plugin
