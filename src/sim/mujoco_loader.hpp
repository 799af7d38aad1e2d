// Owning handles for MuJoCo models and data, and loading an MJCF held in memory (the generated
// model never exists as a file). Written against MuJoCo 2.2.2, which has no string loader.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace stride::sim {

/// Frees an mjModel with mj_deleteModel.
struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
/// Frees an mjData with mj_deleteData.
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Compiles MJCF text through a heap-allocated virtual file system. `file_name` is the name the
/// model has in the VFS (shows in MuJoCo's messages). Throws std::runtime_error with MuJoCo's
/// error text when parsing or compiling fails.
MjModelPtr load_mjcf_string(const std::string& xml, const std::string& file_name = "stride.xml");

/// A fresh mjData for `model` (at qpos0); throws std::runtime_error if MuJoCo cannot allocate it.
MjDataPtr make_data(const mjModel* model);

}  // namespace stride::sim
