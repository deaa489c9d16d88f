# Script mode (cmake -P), run at every build by the reefmap_build_commit target
# (experiments/CMakeLists.txt): writes OUT, a source file defining which commit of SOURCE_DIR the
# build was made from, and rewrites it only when that changes, so an unchanged checkout rebuilds
# nothing. "unknown" when SOURCE_DIR is not the top of a git checkout (a source tarball, even one
# unpacked inside another repository) or git is missing; "+modified" when files that are built
# (anything but Markdown, docs/ and paper/) differ from the commit or are new and not ignored.
set(commit unknown)
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --show-toplevel
                  RESULT_VARIABLE rc OUTPUT_VARIABLE top ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND top)
    file(REAL_PATH "${top}" top)
    file(REAL_PATH "${SOURCE_DIR}" source)
  endif()
  if(rc EQUAL 0 AND top STREQUAL source)
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                    RESULT_VARIABLE rc OUTPUT_VARIABLE head ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(rc EQUAL 0 AND head)
      set(commit ${head})
      # --no-optional-locks: no index refresh, so a commit running meanwhile never finds the
      # index locked by the build.
      execute_process(COMMAND ${GIT_EXECUTABLE} --no-optional-locks -C ${SOURCE_DIR} status
                              --porcelain -- . ":(exclude)*.md" ":(exclude)docs" ":(exclude)paper"
                      RESULT_VARIABLE rc OUTPUT_VARIABLE changes ERROR_QUIET)
      if(rc EQUAL 0 AND changes)
        set(commit "${commit}+modified")
      endif()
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
