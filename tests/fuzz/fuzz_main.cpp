// libFuzzer entry point of one target of fuzz_targets.h, chosen at build time
// (-DREEFMAP_FUZZ_TARGET="name"). Built only with REEFMAP_FUZZ=ON (clang, -fsanitize=fuzzer).

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz/fuzz_targets.h"

namespace {

const reefmap::fuzz::FuzzTarget& Target() {
  static const reefmap::fuzz::FuzzTarget* target = [] {
    for (const auto& t : reefmap::fuzz::FuzzTargets()) {
      if (std::strcmp(t.name, REEFMAP_FUZZ_TARGET) == 0) return &t;
    }
    std::fprintf(stderr, "no fuzz target named %s\n", REEFMAP_FUZZ_TARGET);
    std::abort();
  }();
  return *target;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  reefmap::fuzz::ConfigureForFuzzing();
  Target();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Target().run(data, size);
  return 0;
}
