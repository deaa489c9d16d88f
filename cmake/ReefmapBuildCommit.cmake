# Script mode (cmake -P), run at every build by the reefmap_build_commit target
# (experiments/CMakeLists.txt): writes OUT, a source file defining which commit of SOURCE_DIR the
# build was made from, and rewrites it only when that changes, so an unchanged checkout rebuilds
# nothing. "unknown" when SOURCE_DIR is not a git checkout (a source tarball) or git is missing;
# "+modified" when tracked files differ from the commit.
set(commit unknown)
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                  RESULT_VARIABLE rc OUTPUT_VARIABLE head ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND head)
    set(commit ${head})
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} status --porcelain --untracked-files=no
                    RESULT_VARIABLE rc OUTPUT_VARIABLE changes ERROR_QUIET)
    if(rc EQUAL 0 AND changes)
      set(commit "${commit}+modified")
    endif()
  endif()
endif()
set(text "// Generated at build time by cmake/ReefmapBuildCommit.cmake; do not edit.\n#include \"reefmap/experiments/build_info.h\"\n\nnamespace reefmap {\nconst char* BuildCommit() { return \"${commit}\"; }\n}  // namespace reefmap\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
