#include "reefmap/datasets/io/output_path.h"

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <pwd.h>
#include <unistd.h>

#include "reefmap/core/status.h"
#include "reefmap/core/version.h"
#include "reefmap/datasets/config_dir.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

std::mutex& InputsMutex() {
  static std::mutex m;
  return m;
}

std::vector<fs::path>& Inputs() {
  static std::vector<fs::path> inputs;
  return inputs;
}

fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) c = fs::absolute(p).lexically_normal();
  if (c.filename().empty() && c.has_parent_path() && c != c.root_path()) c = c.parent_path();
  return c;
}

// Whether `a` is `b` or one of b's parent folders (component-wise on canonical paths).
bool IsSameOrParent(const fs::path& a, const fs::path& b) {
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    if (ia->empty()) continue;  // a trailing separator
    if (ib == b.end() || *ia != *ib) return false;
  }
  return true;
}

struct Protected {
  fs::path path;
  std::string what;  // "the home folder", "an input of this command (…)", …
};

std::vector<Protected> SystemPaths() {
  std::vector<Protected> out;
  out.push_back({fs::path("/"), "the file-system root"});
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    out.push_back({Canonical(home), "the home folder"});
  }
  if (const passwd* pw = getpwuid(getuid()); pw != nullptr && pw->pw_dir != nullptr) {
    out.push_back({Canonical(pw->pw_dir), "the home folder"});
  }
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (!ec) out.push_back({Canonical(cwd), "the current folder"});
  const fs::path built_configs = REEFMAP_THIRD_PARTY_CONFIG_DIR;
  out.push_back({Canonical(built_configs.parent_path()), "the reefmap repository"});
  out.push_back({Canonical(ThirdPartyConfigDir()), "reefmap's preset folder"});
  return out;
}

std::vector<Protected> InputPaths() {
  std::lock_guard<std::mutex> lock(InputsMutex());
  std::vector<Protected> out;
  for (const fs::path& p : Inputs()) out.push_back({p, "an input of this command"});
  return out;
}

bool IsEmptyFolder(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder, ec) && fs::directory_iterator(folder, ec) == fs::directory_iterator();
}

}  // namespace

void ProtectInputPath(const fs::path& path) {
  if (path.empty()) return;
  const fs::path c = Canonical(path);
  std::lock_guard<std::mutex> lock(InputsMutex());
  Inputs().push_back(c);
}

void ClearProtectedInputs() {
  std::lock_guard<std::mutex> lock(InputsMutex());
  Inputs().clear();
}

fs::path ResolveOutputPath(const fs::path& path) {
  if (path.empty()) throw InputError("an empty output path");
  fs::path p = fs::absolute(path);
  // A trailing "/", "." or ".." names a folder the kernel resolves: resolve it whole.
  const std::string last = p.filename().string();
  if (last.empty() || last == "." || last == "..") return Canonical(p);
  return Canonical(p.parent_path()) / p.filename();
}

void CheckReplaceableFolder(const fs::path& folder_in) {
  const fs::path folder = ResolveOutputPath(folder_in);
  const std::string name = folder.string();
  std::error_code ec;
  const fs::file_status link_status = fs::symlink_status(folder, ec);
  if (fs::is_symlink(link_status)) {
    throw InputError(name + ": is a symbolic link; --overwrite replaces only folders reefmap "
                     "wrote (give the folder itself, or remove the link)");
  }
  if (!fs::exists(link_status)) return;
  if (!fs::is_directory(link_status)) {
    throw InputError(name + ": is a file, not a folder reefmap wrote; --overwrite replaces only "
                     "reefmap's own output folders (remove the file yourself or choose another path)");
  }
  std::vector<Protected> protect = SystemPaths();
  for (Protected& p : InputPaths()) protect.push_back(std::move(p));
  for (const Protected& p : protect) {
    if (!IsSameOrParent(folder, p.path)) continue;
    const bool same = Canonical(folder) == p.path;
    std::string what = same ? "is " + p.what : "contains " + p.what;
    if (p.what.rfind("an input", 0) == 0 || p.what == "the reefmap repository") {
      what += " (" + p.path.string() + ")";
    }
    throw InputError(name + ": refusing to replace it: it " + what +
                     "; choose a new folder for the output");
  }
  if (!IsEmptyFolder(folder) && !fs::is_regular_file(folder / kOutputMarkerFile, ec)) {
    throw InputError(name + ": refusing to replace it: it holds files reefmap did not write (no " +
                     std::string(kOutputMarkerFile) +
                     " marker); remove it yourself or choose a new folder for the output");
  }
}

void CheckOutputFile(const fs::path& file_in, bool overwrite) {
  const fs::path file = ResolveOutputPath(file_in);
  const std::string name = file.string();
  for (const Protected& p : InputPaths()) {
    if (IsSameOrParent(p.path, file)) {
      throw InputError(name + ": refusing to write it: it " +
                       (p.path == file ? "is " : "is inside ") + p.what + " (" + p.path.string() +
                       "); choose another output path");
    }
  }
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(file, ec);
  if (!fs::exists(status)) return;
  if (fs::is_directory(status)) {
    throw InputError(name + ": is a folder; give the path of the output file");
  }
  if (fs::is_symlink(status)) {
    throw InputError(name + ": is a symbolic link; give the path of the output file itself");
  }
  if (!overwrite) throw InputError(name + ": already exists (pass --overwrite to replace it)");
}

void WriteOutputMarker(const fs::path& folder) {
  const fs::path marker = folder / kOutputMarkerFile;
  std::ofstream out(marker, std::ios::binary | std::ios::trunc);
  out << kReefmapVersion
      << " output folder: `--overwrite` may replace this folder (and only folders holding this "
         "file)\n";
  out.flush();
  if (!out) throw InputError(marker.string() + ": cannot write");
}

void PrepareRunsFolder(const fs::path& root_in) {
  const fs::path root = ResolveOutputPath(root_in);
  const std::string name = root.string();
  std::error_code ec;
  const fs::file_status status = fs::status(root, ec);
  if (fs::exists(status) && !fs::is_directory(status)) {
    throw InputError(name + ": --runs must be a folder, and this is a file");
  }
  if (fs::exists(status) && fs::is_regular_file(root / kOutputMarkerFile, ec)) return;
  if (fs::exists(status) && !IsEmptyFolder(root)) {
    // A runs folder written before the marker existed: a .cache/ folder or complete runs.
    bool runs_inside = fs::is_directory(root / ".cache", ec);
    for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
         !runs_inside && !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it.depth() > 4) it.disable_recursion_pending();  // runs/<exp>/<dataset>/<method>/<seed>/run.json
      runs_inside = it->path().filename() == "run.json";
    }
    if (!runs_inside) {
      throw InputError(name + ": --runs names a folder that holds other files (no " +
                       std::string(kOutputMarkerFile) +
                       " marker and no reefmap runs); choose a new or empty folder for the runs");
    }
  }
  fs::create_directories(root, ec);
  if (ec) throw InputError(name + ": cannot create the runs folder: " + ec.message());
  WriteOutputMarker(root);
}

}  // namespace reefmap
