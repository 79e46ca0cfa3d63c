cmake_minimum_required(VERSION 3.25)
project(foldhand VERSION 0.5.0 LANGUAGES C CXX)

# C++20 throughout; Qhull is used through its reentrant C API (libqhull_r), so no C++17 island.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# A developer convenience only: compile through ccache when it is installed (CI does not need it).
find_program(FOLDHAND_CCACHE ccache)
if(FOLDHAND_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FOLDHAND_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${FOLDHAND_CCACHE})
endif()

option(FOLDHAND_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FOLDHAND_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FOLDHAND_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra)
# GCC 12 reports false positives inside Eigen/Ceres fixed-size Jet code (-Warray-bounds after
# inlining) and std::string concatenation (-Wrestrict, GCC PR 105651). Real out-of-bounds accesses
# are caught by the sanitizer build (FOLDHAND_SANITIZE) instead.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-array-bounds -Wno-restrict)
endif()
if(FOLDHAND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (fuzz/, run by scripts/fuzz): clang only, in their own build dir (build-fuzz).
# The libraries get coverage instrumentation (fuzzer-no-link); only the fuzz/ executables link
# libFuzzer's main. Sanitizer reports abort, so every finding is a crash the fuzzer keeps.
option(FOLDHAND_FUZZ "Build the libFuzzer targets in fuzz/ (clang, -fsanitize=fuzzer,address,undefined)" OFF)
if(FOLDHAND_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_library(QHULL_R_LIB qhull_r REQUIRED)
find_path(QHULL_R_INCLUDE libqhull_r/libqhull_r.h REQUIRED)
add_library(qhull_r_c INTERFACE)
target_link_libraries(qhull_r_c INTERFACE ${QHULL_R_LIB})
target_include_directories(qhull_r_c SYSTEM INTERFACE ${QHULL_R_INCLUDE})

# Every number a command prints can be traced to the tool version recorded beside it.
set(FOLDHAND_VERSION ${PROJECT_VERSION})

# One library per pipeline stage; each folder globs its own sources so that adding a file needs no
# edit here.
# Subfolders that are libraries of their own (their own dependencies, e.g. MuJoCo) are left out of
# their parent folder's glob.
set(FOLDHAND_OWN_LIBRARY_DIRS studies/benchmark)
function(foldhand_library name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "/examples?/")
  foreach(own ${FOLDHAND_OWN_LIBRARY_DIRS})
    if(NOT own STREQUAL dir)
      list(FILTER srcs EXCLUDE REGEX "/${own}/")
    endif()
  endforeach()
  if(srcs)
    add_library(${name} STATIC ${srcs})
  else()
    add_library(${name} INTERFACE)
  endif()
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PUBLIC)
  endif()
  target_include_directories(${name} ${scope} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} ${scope} FOLDHAND_VERSION="${FOLDHAND_VERSION}")
  target_link_libraries(${name} ${scope} ${ARGN})
endfunction()

# The model, as libraries by dependency (issue 17). A file belongs to its folder's library unless
# a library names it (by path without extension, header and source alike): what a file needs
# decides where it goes. tests/layering checks every #include under model/ against this table
# (written to model_libraries.txt in the build tree) and links a program against the core alone.
#   core     hand types and validation, typed get/set by path, kinematics and Jacobians, statics,
#            palm geometry and its dense solver, grasp matrix and its metrics: Eigen and Ceres'
#            header-only Jet (in the system include path; no Ceres library), nothing else
#   solvers  what needs a solver, a hull or a sampler: Ceres' solver (in-hand), Ipopt (the palm's
#            fallback), Qhull (hulls, ε), Boost's Sobol' (workspaces), the fold table; glibc's
#            libmvec (libc6-dev) for the workspace's batched fingertips
#   io       files: the YAML and JSON readers and writers, atomic files, locks, sha256
#   plot     gnuplot figures and the workspace's exports
#   export   URDF and MJCF
set(FOLDHAND_MODEL_LIBRARIES core solvers io plot export)
set(FOLDHAND_MODEL_core_FOLDERS hand kinematics statics palm grasp util control)
set(FOLDHAND_MODEL_core_FILES io/input_error io/number_text io/utf8 io/text_format
  io/namespace_alias)
set(FOLDHAND_MODEL_core_DEPENDS Eigen3::Eigen)
set(FOLDHAND_MODEL_solvers_FOLDERS solvers geometry sampling workspace inhand)
set(FOLDHAND_MODEL_solvers_FILES hand/hand_extent palm/palm_equilibrium palm/palm_table
  palm/palm_interpolator grasp/grasp_workspace grasp/convex_hull_6d grasp/grasp_wrench_space
  grasp/grasp_instance_quality grasp/quality_aggregate)
set(FOLDHAND_MODEL_solvers_DEPENDS foldhand_core Ceres::ceres qhull_r_c Boost::headers
  Threads::Threads mvec ${CMAKE_DL_LIBS})
set(FOLDHAND_MODEL_io_FOLDERS io)
set(FOLDHAND_MODEL_io_FILES hand/hand_read hand/hand_write hand/hand_yaml grasp/contact_csv)
set(FOLDHAND_MODEL_io_DEPENDS foldhand_core yaml-cpp nlohmann_json::nlohmann_json)
set(FOLDHAND_MODEL_plot_FOLDERS plot)
set(FOLDHAND_MODEL_plot_FILES io/gnuplot inhand/inhand_plot workspace/workspace_export)
set(FOLDHAND_MODEL_plot_DEPENDS foldhand_core foldhand_solvers foldhand_io
  nlohmann_json::nlohmann_json)
set(FOLDHAND_MODEL_export_FOLDERS export)
set(FOLDHAND_MODEL_export_FILES)
set(FOLDHAND_MODEL_export_DEPENDS foldhand_core foldhand_solvers foldhand_io)

file(GLOB_RECURSE model_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/model CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/model/*.hpp)
set(model_manifest "")
foreach(file ${model_files})
  string(REGEX REPLACE "\\.[a-z]+$" "" stem ${file})
  string(REGEX REPLACE "/.*$" "" folder ${file})
  set(owner "")
  foreach(lib ${FOLDHAND_MODEL_LIBRARIES})
    if(stem IN_LIST FOLDHAND_MODEL_${lib}_FILES)
      set(owner ${lib})
    endif()
  endforeach()
  if(NOT owner)
    foreach(lib ${FOLDHAND_MODEL_LIBRARIES})
      if(folder IN_LIST FOLDHAND_MODEL_${lib}_FOLDERS)
        set(owner ${lib})
      endif()
    endforeach()
  endif()
  if(NOT owner)
    message(FATAL_ERROR "model/${file}: its folder belongs to no model library; add '${folder}' "
                        "to one of the FOLDHAND_MODEL_<library>_FOLDERS lists in CMakeLists.txt")
  endif()
  string(APPEND model_manifest "file ${owner} model/${file}\n")
  if(file MATCHES "\\.cpp$")
    list(APPEND model_sources_${owner} ${CMAKE_CURRENT_SOURCE_DIR}/model/${file})
  endif()
endforeach()
# Ipopt is loaded on demand (model/solvers/jet_nlp.cpp): its side is a module of its own, the
# only target that links it, so that commands which never solve a program do not load it and
# the 15 libraries it brings.
list(REMOVE_ITEM model_sources_solvers ${CMAKE_CURRENT_SOURCE_DIR}/model/solvers/jet_nlp_ipopt.cpp)
add_library(foldhand_ipopt MODULE model/solvers/jet_nlp_ipopt.cpp)
target_include_directories(foldhand_ipopt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(foldhand_ipopt PRIVATE PkgConfig::IPOPT Eigen3::Eigen)
set_target_properties(foldhand_ipopt PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
foreach(lib ${FOLDHAND_MODEL_LIBRARIES})
  add_library(foldhand_${lib} STATIC ${model_sources_${lib}})
  target_include_directories(foldhand_${lib} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(foldhand_${lib} PUBLIC FOLDHAND_VERSION="${FOLDHAND_VERSION}")
  target_link_libraries(foldhand_${lib} PUBLIC ${FOLDHAND_MODEL_${lib}_DEPENDS})
  string(REPLACE ";" " " deps "${FOLDHAND_MODEL_${lib}_DEPENDS}")
  string(APPEND model_manifest "library ${lib} ${deps}\n")
endforeach()
set_source_files_properties(model/solvers/jet_nlp.cpp PROPERTIES COMPILE_DEFINITIONS
  "FOLDHAND_IPOPT_MODULE=\"$<TARGET_FILE:foldhand_ipopt>\"")
add_dependencies(foldhand_solvers foldhand_ipopt)
# Written only when it changes, so that a re-run of CMake does not make the layering test stale.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/model_libraries.txt.new "${model_manifest}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/model_libraries.txt.new
  ${CMAKE_CURRENT_BINARY_DIR}/model_libraries.txt COPYONLY)
# The whole model, for the stages above it (calibration, optimisation, firmware, studies, CLI).
add_library(foldhand_model INTERFACE)
target_link_libraries(foldhand_model INTERFACE foldhand_core foldhand_solvers foldhand_io
  foldhand_plot foldhand_export)
foldhand_library(foldhand_calibrate calibrate foldhand_model)
foldhand_library(foldhand_firmware_params firmware_params foldhand_model foldhand_calibrate)
# The header's C helpers: a checked-in C file embedded into the generator at build time.
include(${CMAKE_CURRENT_SOURCE_DIR}/firmware_params/runtime/embed_runtime.cmake)
foldhand_library(foldhand_optimize optimize foldhand_model NLopt::nlopt)
# Table II in MuJoCo (studies/benchmark/): Debian's libmujoco-dev, linked privately so that its
# include paths reach no other target.
find_package(mujoco REQUIRED)
foldhand_library(foldhand_benchmark studies/benchmark foldhand_model)
target_link_libraries(foldhand_benchmark PRIVATE mujoco::mujoco)
foldhand_library(foldhand_studies studies foldhand_model foldhand_optimize foldhand_calibrate
  foldhand_benchmark)

# The command-line front end: one file per subcommand under cli/, registered at static-init time.
# foldhand-full has every command. foldhand, the one users run, has the commands that need none
# of MuJoCo, Ceres' solver and NLopt, linked --as-needed so that it loads 9 shared libraries,
# not 42 (Ipopt comes on demand, below; issue 18: start-up ≈ 6 ms instead of ≈ 16 ms); for any
# other command it executes foldhand-full (cli/main.cpp). A command is light only with its parent
# and children.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# The command files read options and hand the work to the libraries (compiled at the build type's
# level); CLI11 2.1 is header-only, and its inline code is compiled again in each of them: -O1 in
# Release keeps the build shorter (the same results: no -ffast-math, so no -O level changes the
# arithmetic).
set_source_files_properties(${cli_srcs} PROPERTIES COMPILE_OPTIONS $<$<CONFIG:Release>:-O1>)
set(FOLDHAND_LIGHT_COMMANDS firmware grasp hand hand_export hand_plot palm quality springs table1
  version workspace)
set(cli_light_srcs "")
foreach(c ${FOLDHAND_LIGHT_COMMANDS})
  list(APPEND cli_light_srcs ${CMAKE_CURRENT_SOURCE_DIR}/cli/${c}.cpp)
endforeach()
set(cli_other_srcs ${cli_srcs})
list(REMOVE_ITEM cli_other_srcs ${cli_light_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
set(cli_libraries CLI11::CLI11 foldhand_studies foldhand_benchmark foldhand_firmware_params
  foldhand_optimize foldhand_calibrate foldhand_model)
# The light commands compiled once, for both executables; main.cpp once for each.
add_library(foldhand_cli_light OBJECT ${cli_light_srcs})
target_include_directories(foldhand_cli_light PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(foldhand_cli_light PRIVATE ${cli_libraries})
add_executable(foldhand-full cli/main.cpp ${cli_other_srcs} $<TARGET_OBJECTS:foldhand_cli_light>)
add_executable(foldhand cli/main.cpp $<TARGET_OBJECTS:foldhand_cli_light>)
foreach(exe foldhand-full foldhand)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${cli_libraries})
endforeach()
target_compile_definitions(foldhand PRIVATE FOLDHAND_FULL_CLI="foldhand-full")
target_link_options(foldhand PRIVATE -Wl,--as-needed)
add_dependencies(foldhand foldhand-full)

if(FOLDHAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The benchmark's tests run MuJoCo themselves (tests/benchmark/).
  if(TARGET test_benchmark)
    target_link_libraries(test_benchmark PRIVATE foldhand_benchmark mujoco::mujoco)
  endif()
endif()
if(FOLDHAND_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FOLDHAND_FUZZ)
  add_subdirectory(fuzz)
endif()
