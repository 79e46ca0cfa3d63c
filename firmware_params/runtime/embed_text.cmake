# cmake -DIN=<text file> -DOUT=<file.inc> -DDELIM=<raw-string delimiter> -P embed_text.cmake
#
# Writes IN's bytes as one C++ raw string literal to OUT, for `#include "OUT"` inside an
# initialiser: how the firmware generator carries firmware_params/runtime/hand_params_runtime.h
# (a file is read at build time, not at run time, so the installed binary needs no source tree).
# OUT is rewritten only when its text changes, so touching IN without editing it rebuilds nothing.
if(NOT DEFINED IN OR NOT DEFINED OUT OR NOT DEFINED DELIM)
  message(FATAL_ERROR "embed_text.cmake needs -DIN, -DOUT and -DDELIM")
endif()
file(READ "${IN}" text)
string(FIND "${text}" ")${DELIM}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string terminator )${DELIM}\"")
endif()
set(inc "// Generated from ${IN} by embed_text.cmake: do not edit.\nR\"${DELIM}(${text})${DELIM}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
  if(old STREQUAL inc)
    return()
  endif()
endif()
file(WRITE "${OUT}" "${inc}")
