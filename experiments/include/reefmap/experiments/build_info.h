#pragma once
// Which code made a result: the version and the git commit this binary was built from, recorded
// in every run's run.json and every generated sequence's provenance, and printed by
// `reefmap --version`.

#include <string>

namespace reefmap {

// The commit of the source tree at build time: 12 hex digits, "+modified" appended when tracked
// files differed from it, or "unknown" outside a git checkout (generated at build time).
const char* BuildCommit();

// "reefmap <version> (commit <BuildCommit()>)".
std::string BuildIdentity();

}  // namespace reefmap
