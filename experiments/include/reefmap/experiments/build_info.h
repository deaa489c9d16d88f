#pragma once
// Which code made a result: the version and the git commit this binary was built from, recorded
// in every run's run.json and every generated sequence's provenance, and printed by
// `reefmap --version`.

#include <string>

namespace reefmap {

// The commit of the source tree at build time (cmake/ReefmapBuildCommit.cmake): 12 hex digits,
// "+modified" appended when files other than Markdown, docs/ and paper/ differed from it or were
// new, or "unknown" when the source folder is not the top of a git checkout.
const char* BuildCommit();

// "reefmap <version> (commit <BuildCommit()>)".
std::string BuildIdentity();

}  // namespace reefmap
