#include "map_io/atomic_write.h"

#include <system_error>

#include "reefmap/core/status.h"

namespace reefmap::map_io {

void WriteAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) {
      throw InputError(path.string() + ": cannot create folder " + path.parent_path().string() +
                       ": " + ec.message());
    }
  }
  fs::path tmp = path;
  tmp += ".tmp";
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw InputError(path.string() + ": cannot move the written file into place: " + ec.message());
  }
}

}  // namespace reefmap::map_io
