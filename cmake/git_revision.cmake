# cmake -DSOURCE_DIR=S -DGIT=git -DVERSION=V -DIN=version.cpp.in -DOUT=version.cpp -P git_revision.cmake
# Writes OUT from IN with GRASPCELL_VERSION = V and GRASPCELL_GIT_REVISION =
# S's commit (12 hex digits, "-dirty" when tracked files differ from it), or
# "unknown" when S is not the top of a git checkout or GIT is not a program.
# OUT is rewritten only when its text changes, so an unchanged revision
# rebuilds nothing.
set(GRASPCELL_VERSION ${VERSION})
set(GRASPCELL_GIT_REVISION unknown)
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse --show-toplevel
                  OUTPUT_VARIABLE top OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status ERROR_QUIET)
  # A source tree unpacked inside some other checkout is not that checkout's revision.
  if(status EQUAL 0 AND top)
    file(REAL_PATH ${top} top)
    file(REAL_PATH ${SOURCE_DIR} source)
  endif()
  if(status EQUAL 0 AND top STREQUAL source)
    execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} describe --always --dirty --abbrev=12 --exclude=*
                    OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE status ERROR_QUIET)
    if(status EQUAL 0 AND revision)
      set(GRASPCELL_GIT_REVISION ${revision})
    endif()
  endif()
endif()
configure_file(${IN} ${OUT} @ONLY)
