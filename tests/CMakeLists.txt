find_package(GTest REQUIRED)
include(GoogleTest)

# Build time: a fresh clone's ./run-tests is mostly the build, and the test files were 44 % of its
# compile time. In Release they are compiled at -O1 and share one precompiled header of the
# system headers most of them include: the code under test is compiled into the libraries at the
# build type's level (-O3), the test files' own code is set-up and assertions (IEEE arithmetic
# without -ffast-math: the same results at any -O). Measured on a fresh build tree, two jobs:
# the test files' compile time 628 -> 408 CPU-s (the cli/ files' -O1, CMakeLists.txt: 244 ->
# 169), the whole build 753 -> 580 s; ctest -j2 156.7 s before, 156.8 s after.
set(FOLDHAND_TEST_PCH <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <ceres/jet.h>
  <nlohmann/json.hpp> <algorithm> <array> <cmath> <cstdio> <filesystem> <fstream> <map> <random>
  <regex> <set> <sstream> <string> <vector>)
set(FOLDHAND_TEST_OPT $<$<CONFIG:Release>:-O1>)
set(FOLDHAND_TEST_LIBRARIES foldhand_studies foldhand_firmware_params foldhand_optimize
  foldhand_calibrate foldhand_model GTest::gtest GTest::gtest_main GTest::gmock)
# The header is compiled once, in a target of its own with the test programs' flags.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_pch_owner.cpp "")
add_library(foldhand_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch_owner.cpp)
target_link_libraries(foldhand_test_pch PRIVATE ${FOLDHAND_TEST_LIBRARIES})
target_compile_options(foldhand_test_pch PRIVATE ${FOLDHAND_TEST_OPT})
target_precompile_headers(foldhand_test_pch PRIVATE ${FOLDHAND_TEST_PCH})

# One test executable per pipeline area (tests/<area>/*.cpp); tests find the repository and the
# built CLI through these definitions.
file(GLOB areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${areas})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area})
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
    if(srcs)
      set(exe test_${area})
      add_executable(${exe} ${srcs})
      target_compile_options(${exe} PRIVATE ${FOLDHAND_TEST_OPT})
      if(area STREQUAL "layering")
        # The layering test links the core library alone: it runs only if the core needs nothing
        # else (tests/layering/layering_test.cpp). Without the other libraries' definitions it
        # cannot share their precompiled header (GCC wants the same macros): it has none.
        target_link_libraries(${exe} PRIVATE foldhand_core GTest::gtest GTest::gtest_main)
      else()
        target_link_libraries(${exe} PRIVATE ${FOLDHAND_TEST_LIBRARIES})
        target_precompile_headers(${exe} REUSE_FROM foldhand_test_pch)
      endif()
      target_compile_definitions(${exe} PRIVATE
        FOLDHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        FOLDHAND_BINARY_DIR="${PROJECT_BINARY_DIR}"
        FOLDHAND_CLI="$<TARGET_FILE:foldhand>")
      add_dependencies(${exe} foldhand)
      gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

# The model exports are checked by the formats' own readers: urdfdom parses the URDF, MuJoCo loads
# the MJCF and computes its forward kinematics (tests/export/). Test-only dependencies: only the
# test build needs them (FOLDHAND_BUILD_TESTS), the tool itself links neither.
find_package(urdfdom QUIET)
find_package(mujoco QUIET)
if(urdfdom_FOUND AND mujoco_FOUND)
  target_link_libraries(test_export PRIVATE urdfdom::urdfdom_model mujoco::mujoco)
else()
  message(FATAL_ERROR "urdfdom or MuJoCo not found (liburdfdom-dev, libmujoco-dev): the export "
                      "tests need them; scripts/install-deps installs them")
endif()
