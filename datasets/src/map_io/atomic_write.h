#pragma once
// Write-to-temporary-then-rename, shared by the map writers.

#include <filesystem>
#include <functional>

namespace reefmap::map_io {

// Calls write(tmp_path) for a temporary path next to `path`, then renames it onto `path`.
// Creates missing parent folders. Removes the temporary file and throws InputError naming `path`
// if writing or renaming fails; `write` itself reports failure by throwing.
void WriteAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path&)>& write);

}  // namespace reefmap::map_io
