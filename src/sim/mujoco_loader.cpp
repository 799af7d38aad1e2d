#include "sim/mujoco_loader.hpp"

#include <array>
#include <cstring>
#include <stdexcept>

namespace stride::sim {
namespace {

/// Owns an mjVFS on the heap: it is ~2 MB (2000 names of 1000 chars), too big for a stack.
struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

}  // namespace

MjModelPtr load_mjcf_string(const std::string& xml, const std::string& file_name) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  // 2.2.2 has no mj_addBufferVFS: make an empty file of the right size and fill it.
  const int size = static_cast<int>(xml.size());
  const int made = mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), size);
  if (made != 0) {
    throw std::runtime_error("MuJoCo VFS: cannot create '" + file_name +
                             (made == 1 ? "' (VFS full)" : "' (name exists)"));
  }
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  if (index < 0) throw std::runtime_error("MuJoCo VFS: '" + file_name + "' vanished");
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());

  std::array<char, 1024> error{};
  MjModelPtr model(
      mj_loadXML(file_name.c_str(), vfs.get(), error.data(), static_cast<int>(error.size())));
  if (!model) {
    throw std::runtime_error("MuJoCo cannot load MJCF '" + file_name + "': " + error.data());
  }
  return model;
}

MjDataPtr make_data(const mjModel* model) {
  MjDataPtr data(mj_makeData(model));
  if (!data) throw std::runtime_error("MuJoCo cannot allocate mjData");
  return data;
}

}  // namespace stride::sim
