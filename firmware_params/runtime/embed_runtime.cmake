# Embeds the checked-in C helpers (hand_params_runtime.h) into foldhand_firmware_params at build
# time; included from the top-level CMakeLists.txt after the library is defined. A build-time step
# (not configure-time file(READ)), so editing the C file rebuilds one object without re-running
# CMake.
set(FOLDHAND_RUNTIME_H ${CMAKE_CURRENT_LIST_DIR}/hand_params_runtime.h)
set(FOLDHAND_RUNTIME_INC ${CMAKE_CURRENT_BINARY_DIR}/generated/firmware_params/hand_params_runtime.inc)
add_custom_command(
  OUTPUT ${FOLDHAND_RUNTIME_INC}
  COMMAND ${CMAKE_COMMAND} -DIN=${FOLDHAND_RUNTIME_H} -DOUT=${FOLDHAND_RUNTIME_INC}
          -DDELIM=foldhand_runtime -P ${CMAKE_CURRENT_LIST_DIR}/embed_text.cmake
  DEPENDS ${FOLDHAND_RUNTIME_H} ${CMAKE_CURRENT_LIST_DIR}/embed_text.cmake
  COMMENT "Embedding firmware_params/runtime/hand_params_runtime.h"
  VERBATIM)
target_sources(foldhand_firmware_params PRIVATE ${FOLDHAND_RUNTIME_INC})
target_include_directories(foldhand_firmware_params PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The one object that includes the .inc waits for it (Makefiles do not order generated headers).
get_filename_component(FOLDHAND_RUNTIME_CPP ${CMAKE_CURRENT_LIST_DIR}/../runtime_text.cpp ABSOLUTE)
set_source_files_properties(${FOLDHAND_RUNTIME_CPP} PROPERTIES OBJECT_DEPENDS ${FOLDHAND_RUNTIME_INC})
