#pragma once
// Where reefmap may write an output, and what `--overwrite` may replace.
//
// Every verb that writes an output folder (map, generate, simulate, the runs of `run`) stages
// it and renames it into place (StagedFolder); an existing folder there is replaced only with
// --overwrite and only when CheckReplaceableFolder accepts it. It refuses:
//   - the file-system root, the home folder, the current folder, and any folder containing one
//     of them;
//   - the reefmap repository (the source tree whose presets this build reads) and its parents;
//   - every input of the command (ProtectInputPath) and any folder containing one: the sequence
//     being mapped, the spec or config being read;
//   - a file, a symbolic link, anything but a folder;
//   - a non-empty folder without reefmap's marker file (kOutputMarkerFile), which reefmap writes
//     into every output folder it creates: a folder of someone else's files is never deleted.
// Paths are compared as the kernel resolves them: "dir/.", "dir/sub/.." and symbolic links in
// the parent all name the folder they lead to.

#include <filesystem>
#include <string>
#include <vector>

namespace reefmap {

// Written into every output folder reefmap creates; its presence lets --overwrite replace it.
inline constexpr const char* kOutputMarkerFile = ".reefmap-output";

// Records an input of this process (a folder or a file): no output may replace it or a folder
// containing it, and no output file may be written inside it. Thread-safe.
void ProtectInputPath(const std::filesystem::path& path);
// Forgets every recorded input (for library users that run several commands in one process).
void ClearProtectedInputs();

// `path` made absolute, with ".", ".." and symbolic links of its parent resolved as the kernel
// resolves them; the last component itself is kept (a link there is not followed), unless it
// is "." or "..".
std::filesystem::path ResolveOutputPath(const std::filesystem::path& path);

// Throws InputError naming `folder` and the rule when --overwrite may not replace it (above).
// `folder` must exist.
void CheckReplaceableFolder(const std::filesystem::path& folder);

// Throws InputError when `file` may not be written as an output file: it exists and `overwrite`
// is off; it is a folder or a symbolic link; it is an input, or inside an input folder.
void CheckOutputFile(const std::filesystem::path& file, bool overwrite);

// Throws InputError when `root` may not hold runs (reefmap run --runs): it is a file, or a
// non-empty folder that holds neither the marker file nor reefmap runs (a `.cache/` folder or a
// run.json below it). Creates the folder and its marker file otherwise.
void PrepareRunsFolder(const std::filesystem::path& root);

// Writes the marker file into `folder` (which must exist); throws InputError when it cannot.
void WriteOutputMarker(const std::filesystem::path& folder);

}  // namespace reefmap
