# Fails when a file under DIR includes a header whose name matches the regular expression
# FORBIDDEN (the part after `#include <` or `#include "`). WHAT says, in the failure message, what
# the folder must stay. One script for every layering rule (tests/CMakeLists.txt):
#   cmake -DDIR=<folder> -DFORBIDDEN=<regex> -DWHAT=<rule> -P check_includes.cmake
if(NOT DIR OR NOT FORBIDDEN OR NOT WHAT)
  message(FATAL_ERROR "check_includes.cmake needs -DDIR, -DFORBIDDEN and -DWHAT")
endif()
file(GLOB_RECURSE files "${DIR}/*.h" "${DIR}/*.cc")
if(NOT files)
  message(FATAL_ERROR "no sources under ${DIR}")
endif()
set(bad "")
foreach(f ${files})
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](${FORBIDDEN})")
  if(lines)
    list(APPEND bad "${f}: ${lines}")
  endif()
endforeach()
if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "${WHAT}:\n${bad}")
endif()
list(LENGTH files n)
message(STATUS "${DIR}: ${n} files, none includes a forbidden header")
