#pragma once
// The fuzz targets: one per parser of outside data. Each takes one input (the bytes of a file),
// writes it where the parser expects a file and calls the parser. A parser may accept the input
// or reject it with InputError; anything else (another exception, a crash, a sanitizer report,
// a leak, a hang or a huge allocation) is a finding.
//
// The same targets serve the libFuzzer binaries (fuzz_main.cpp, built with REEFMAP_FUZZ=ON and
// clang) and the replay test (test_fuzz_corpus.cpp), which runs every file of the seed corpora
// and of the regression folders through them in every build.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace reefmap::fuzz {

struct FuzzTarget {
  const char* name;  // also the corpus folder: tests/fuzz/corpus/<name>/
  // True when the parser accepted the input, false when it threw InputError.
  bool (*run)(const std::uint8_t* data, std::size_t size);
};

// For test names and messages.
inline void PrintTo(const FuzzTarget& target, std::ostream* os) { *os << target.name; }

// Every target, in a fixed order.
const std::vector<FuzzTarget>& FuzzTargets();

// Limits that keep one input cheap (small images, small matrices); set once per process.
void ConfigureForFuzzing();

}  // namespace reefmap::fuzz
