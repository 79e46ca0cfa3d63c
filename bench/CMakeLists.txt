find_package(benchmark REQUIRED)
# One benchmark program per file under bench/.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE foldhand_studies foldhand_firmware_params foldhand_optimize
    foldhand_calibrate foldhand_model benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE FOLDHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# bench_kdl times the fingertip and its Jacobian beside Orocos KDL, the kinematics library of ROS
# (issue 18, aim 2): Debian's liborocos-kdl-dev, linked by this program only.
find_package(orocos_kdl REQUIRED)
target_include_directories(bench_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(bench_kdl PRIVATE ${orocos_kdl_LIBRARIES})
