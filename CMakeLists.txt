cmake_minimum_required(VERSION 3.25)
project(scarp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCARP_WERROR "Treat warnings as errors on project code" ON)
option(SCARP_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SCARP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SCARP_BUILD_TESTS "Build the unit tests" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)  # libfmt-dev: number formatting

# Flags shared by every project target (not by third-party code).
add_library(scarp_flags INTERFACE)
target_compile_options(scarp_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${SCARP_WERROR}>:-Werror>)
# IEEE-exact arithmetic everywhere (no -ffast-math, no FMA contraction): the scalar and AVX2
# kernels, and every thread count, must give bit-identical results.
target_compile_options(scarp_flags INTERFACE -ffp-contract=off $<$<CONFIG:Release>:-O3 -march=x86-64-v2 -fno-math-errno>)
if(SCARP_SANITIZE)
  target_compile_options(scarp_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(scarp_flags INTERFACE -fsanitize=address,undefined)
endif()
if(SCARP_FUZZ)
  target_compile_options(scarp_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(scarp_flags INTERFACE -fsanitize=address,undefined)
endif()

# One static library per architectural layer; each globs its own folder so that adding a
# source file never needs a CMake edit.  Dependencies point downward only:
#   cli -> experiment -> {analysis, output, io, config} -> engine
# and among the middle ones output -> {analysis, io}, config -> io (the measured-data CSVs).
function(scarp_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  if(_src)
    add_library(scarp_${name} STATIC ${_src})
    target_include_directories(scarp_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(scarp_${name} PUBLIC scarp_flags ${M_DEPS})
  else()  # a layer with headers only (so far)
    add_library(scarp_${name} INTERFACE)
    target_include_directories(scarp_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(scarp_${name} INTERFACE scarp_flags ${M_DEPS})
  endif()
endfunction()

scarp_module(engine DEPS OpenMP::OpenMP_CXX fmt::fmt)
scarp_module(io DEPS scarp_engine ZLIB::ZLIB)
scarp_module(config DEPS scarp_engine scarp_io tomlplusplus::tomlplusplus)
scarp_module(analysis DEPS scarp_engine fmt::fmt)
scarp_module(output DEPS scarp_analysis scarp_io PkgConfig::CAIRO)
scarp_module(experiment DEPS scarp_engine scarp_io scarp_config scarp_analysis scarp_output fmt::fmt)
target_compile_definitions(scarp_experiment PUBLIC SCARP_VERSION="${PROJECT_VERSION}")

file(GLOB _cli_src CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(scarp ${_cli_src})
target_link_libraries(scarp PRIVATE scarp_experiment CLI11::CLI11)

if(SCARP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # Specimens shared by the tests of one ctest run (tests/support/test_files.h): emptied first.
  set(_test_cache ${CMAKE_BINARY_DIR}/test-cache)
  add_test(NAME clear_test_cache COMMAND ${CMAKE_COMMAND} -E rm -rf ${_test_cache})
  set_tests_properties(clear_test_cache PROPERTIES FIXTURES_SETUP scarp_test_cache)
  # One test binary per layer, so a layer can be built and tested on its own.
  foreach(layer engine io config analysis output experiment cli)
    file(GLOB _tsrc CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${layer}/*.cpp)
    if(_tsrc)
      add_executable(test_${layer} ${_tsrc})
      target_link_libraries(test_${layer} PRIVATE scarp_experiment GTest::gtest_main)
      target_include_directories(test_${layer} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
      target_compile_definitions(test_${layer} PRIVATE
        SCARP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SCARP_BINARY="$<TARGET_FILE:scarp>"
        SCARP_TEST_CACHE_DIR="${_test_cache}")
      add_dependencies(test_${layer} scarp)
      # passive OpenMP waiting: tests share 2 cores with each other (ctest -j2)
      gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive"
                   FIXTURES_REQUIRED scarp_test_cache)
    endif()
  endforeach()
  # The fidelity study's Python helpers (examples/fidelity), on constructed sweeps.
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME examples_paired COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/examples/test_paired.py)
  set_tests_properties(examples_paired PROPERTIES TIMEOUT 120)
  # Tests that need the machine to themselves (a deliberately loaded core): one binary each,
  # run alone.
  file(GLOB _ssrc CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/serial/*.cpp)
  foreach(f ${_ssrc})
    get_filename_component(_n ${f} NAME_WE)
    add_executable(${_n} ${f})
    target_link_libraries(${_n} PRIVATE scarp_engine GTest::gtest_main)
    target_include_directories(${_n} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    add_test(NAME ${_n} COMMAND ${_n})
    # label "scheduler": what they assert depends on the host's scheduler meeting the load
    # they make, which a sanitized build's slower steps blur (scripts/test.sh leaves them out)
    set_tests_properties(${_n} PROPERTIES RUN_SERIAL TRUE TIMEOUT 300 LABELS scheduler)
  endforeach()
endif()

if(SCARP_FUZZ)
  # Every fuzz/*.cpp is a libFuzzer target.  They link the input layers only (config, io and
  # the engine below them), so they build quickly and do not wait on the upper layers;
  # `scarp_fuzz` builds them all (scripts/test.sh runs each on a copy of fuzz/corpus/<name>/).
  file(GLOB _fsrc CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/*.cpp)
  add_custom_target(scarp_fuzz)
  foreach(f ${_fsrc})
    get_filename_component(_n ${f} NAME_WE)
    add_executable(${_n} ${f})
    target_link_libraries(${_n} PRIVATE scarp_config scarp_io)
    target_link_options(${_n} PRIVATE -fsanitize=fuzzer)
    add_dependencies(scarp_fuzz ${_n})
  endforeach()
endif()
