# One libFuzzer executable per fuzz/fuzz_<target>.cpp (configured only with -DFOLDHAND_FUZZ=ON;
# scripts/fuzz does that in build-fuzz/). The contract checks live in fuzz/contracts.hpp, shared
# with the ordinary test suite's replay of tests/fuzz_regressions/ (tests/reliability/).
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE foldhand_studies foldhand_benchmark foldhand_optimize
    foldhand_calibrate foldhand_model)
endforeach()
