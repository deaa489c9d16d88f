#!/usr/bin/env bash
# The installed package as a user sees it: `cmake --install` of the build into a fresh prefix,
# then examples/consumer (find_package(reefmap)) configured, built and run against that prefix
# alone, and the installed tree checked for what must and must not be in it.
#   consumer_test.sh <reefmap build folder> <reefmap source folder> <work folder> [<C compiler>
#                    <C++ compiler>]   (the compilers of the reefmap build; default: CMake's)
set -euo pipefail
build="$1"
source="$2"
work="$3"
compilers=()
if [ $# -ge 5 ]; then compilers=(-DCMAKE_C_COMPILER="$4" -DCMAKE_CXX_COMPILER="$5"); fi
prefix="$work/prefix"
rm -rf "$work"
mkdir -p "$work"

cmake --install "$build" --prefix "$prefix" > "$work/install.log"

# Public headers in, internal ones out; the version header generated from the project version.
config=$(dirname "$(find "$prefix" -name reefmapConfig.cmake | head -n 1)")
libdir=$(dirname "$(dirname "$config")")
for f in "$config/reefmapConfig.cmake" "$config/reefmapConfigVersion.cmake" \
         "$prefix/include/reefmap/core/mapping/surfel_mapper.h" \
         "$prefix/include/reefmap/core/navigation/nmpc.h" \
         "$prefix/include/reefmap/core/version.h"; do
  [ -f "$f" ] || { echo "FAIL: not installed: $f"; exit 1; }
done
if [ -n "$(find "$prefix/include" -path '*/internal/*')" ]; then
  echo "FAIL: internal headers installed: $(find "$prefix/include" -path '*/internal/*')"
  exit 1
fi
version=$(sed -n 's/^project(reefmap VERSION \([0-9.]*\).*/\1/p' "$source/CMakeLists.txt")
grep -q "\"reefmap $version\"" "$prefix/include/reefmap/core/version.h" ||
  { echo "FAIL: installed version.h does not say reefmap $version"; exit 1; }
# The NMPC lives in the navigation library alone: mapping code links without it.
nav_objects=$(ar t "$libdir/libreefmap_core.a" | grep -c -E '^(nmpc|mission|auv_model)\.cpp\.o$' || true)
[ "$nav_objects" = 0 ] || { echo "FAIL: libreefmap_core.a holds navigation objects"; exit 1; }
ar t "$libdir/libreefmap_navigation.a" | grep -q '^nmpc\.cpp\.o$' ||
  { echo "FAIL: libreefmap_navigation.a has no nmpc.cpp.o"; exit 1; }

# The consumer sees the install prefix only (no package registry, not this build's tree).
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$source/examples/consumer" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "${compilers[@]}" \
      "${launcher[@]}" \
      > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/map_room" "$work/room.ply"
echo "PASS: consumer of the installed reefmap $version"
