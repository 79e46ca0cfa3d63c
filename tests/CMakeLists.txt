find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per pipeline area (tests/<area>/*.cpp); tests find the repository and the
# built CLI through these definitions.
file(GLOB areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${areas})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area})
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
    if(srcs)
      set(exe test_${area})
      add_executable(${exe} ${srcs})
      if(area STREQUAL "layering")
        # The layering test links the core library alone: it runs only if the core needs nothing
        # else (tests/layering/layering_test.cpp).
        target_link_libraries(${exe} PRIVATE foldhand_core GTest::gtest GTest::gtest_main)
      else()
        target_link_libraries(${exe} PRIVATE foldhand_studies foldhand_firmware_params
          foldhand_optimize foldhand_calibrate foldhand_model GTest::gtest GTest::gtest_main
          GTest::gmock)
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
