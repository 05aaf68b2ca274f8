cmake_minimum_required(VERSION 3.22)
project(lanes LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# No host-specific -march flag: Highway compiles every x86 target into one binary and picks at run time.
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positives inside std::string concatenation (GCC bug 105651).
  add_compile_options(-Wno-restrict)
elseif(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # simd/ pins fp-contract with a GCC pragma; clang gets -ffp-contract=off on lanes_simd instead.
  add_compile_options(-Wno-unknown-pragmas)
endif()

# Hostile-input builds (see fuzz/ and `make test-asan`, `make fuzz`), each in its own build
# directory. LANES_SANITIZE: everything, tests included, with AddressSanitizer (leaks too) and
# UndefinedBehaviorSanitizer, any report fatal. LANES_FUZZ (clang only, implies
# LANES_SANITIZE): also the libFuzzer targets lanes_fuzz_*, with coverage instrumentation on
# every layer but simd/ (see below).
option(LANES_SANITIZE "Build everything with ASan + UBSan" OFF)
option(LANES_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(LANES_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LANES_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(LANES_SANITIZE ON)
endif()
if(LANES_SANITIZE)
  # ASan everywhere; UBSan on every target but the Highway kernels (lanes_simd, see the end of
  # this file): with both, clang needs over 15 minutes for one kernel file on these machines.
  add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(lanes_ubsan -fsanitize=undefined -fno-sanitize-recover=all)
endif()

find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(pugixml REQUIRED)
find_package(PNG REQUIRED)
# Mitsuba's .serialized meshes are zlib streams (Debian's zlib1g-dev).
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# xxHash (Debian's libxxhash-dev) hashes the scene's input files; it ships pkg-config only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(embree 3 QUIET)  # benchmarks' yardstick only, never linked into the renderer
# Distributed rendering (src/distributed) when MPI is there. Not in the sanitizer builds: Open
# MPI's own allocations at exit would fail LeakSanitizer, and its shared-memory transport
# confuses ASan; those builds run the single-process renderer, and the MPI tests skip.
option(LANES_MPI "Build distributed rendering on MPI when MPI is found" ON)
if(LANES_MPI AND NOT LANES_SANITIZE)
  # The C API through the C++ component (no C compiler needed); not the deprecated C++ bindings.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
endif()

# One static library per layer (see docs/architecture.md); sources are every .cc in the layer's
# folder and its family subfolders.
function(lanes_layer name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cc)
  list(FILTER srcs EXCLUDE REGEX "_test\\.cc$")
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARGN})
endfunction()

lanes_layer(lanes_core src/core TBB::tbb PkgConfig::XXHASH)
lanes_layer(lanes_simd simd lanes_core hwy::hwy)
# The kernels must round exactly like the scalar reference (bit-identical hits, watertight
# edges): no fused multiply-adds behind our back.
target_compile_options(lanes_simd PRIVATE -ffp-contract=off)
lanes_layer(lanes_geometry src/geometry lanes_core tinyobjloader::tinyobjloader ZLIB::ZLIB)
lanes_layer(lanes_accel src/accel lanes_geometry lanes_simd TBB::tbb)
lanes_layer(lanes_io src/io lanes_core OpenEXR::OpenEXR PNG::PNG)
lanes_layer(lanes_scene src/scene lanes_core pugixml::pugixml)
lanes_layer(lanes_render src/render lanes_scene lanes_geometry lanes_accel lanes_io TBB::tbb)
# Measuring and checking: benchmarks' support, ray sets, brute-force references, the
# statistical test runners. Above render, below app, bench, tests and fuzz.
lanes_layer(lanes_harness src/harness lanes_render)
if(MPI_CXX_FOUND)
  # One rank's view of an MPI job: tile dispatch, tile transfer, collective checks.
  lanes_layer(lanes_distributed src/distributed lanes_render MPI::MPI_CXX)
  lanes_layer(lanes_app src/app lanes_harness lanes_distributed)
  target_compile_definitions(lanes_app PUBLIC LANES_HAVE_MPI=1)
else()
  lanes_layer(lanes_app src/app lanes_harness)
endif()
if(LANES_FUZZ)
  # Coverage feedback for libFuzzer on the parsers and everything they feed. Not on simd/:
  # comparison tracing in the hot kernels slows the sanitizer test suite for little gain
  # (the kernels' inputs are checked against brute force instead).
  foreach(layer lanes_core lanes_geometry lanes_accel lanes_io lanes_scene lanes_render lanes_harness lanes_app)
    target_compile_options(${layer} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()

# The fuzz targets' bodies (fuzz/fuzz_targets.h): in every build, because the regression test
# replays the checked-in corpus and crash reproducers through them.
file(GLOB fuzz_target_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/*.cc)
list(FILTER fuzz_target_srcs EXCLUDE REGEX "_fuzzer\\.cc$")
add_library(lanes_fuzz_targets STATIC ${fuzz_target_srcs})
target_link_libraries(lanes_fuzz_targets PUBLIC lanes_harness)
target_compile_definitions(lanes_fuzz_targets PRIVATE LANES_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(LANES_FUZZ)
  target_compile_options(lanes_fuzz_targets PRIVATE -fsanitize=fuzzer-no-link)
  file(GLOB fuzzer_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/*_fuzzer.cc)
  foreach(src ${fuzzer_srcs})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "_fuzzer$" "" name ${name})
    add_executable(lanes_fuzz_${name} ${src})
    target_link_libraries(lanes_fuzz_${name} PRIVATE lanes_fuzz_targets)
    target_link_options(lanes_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND lanes_fuzzers lanes_fuzz_${name})
  endforeach()
endif()

add_executable(lanes src/app/main.cpp)
target_link_libraries(lanes PRIVATE lanes_app)

# Tool that writes the bundled default scene's mesh (scenes/default).
add_executable(lanes_make_default_scene scenes/make_default_scene.cpp)
target_link_libraries(lanes_make_default_scene PRIVATE lanes_core)

enable_testing()
file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cc)
add_executable(lanes_tests ${test_srcs})
target_link_libraries(lanes_tests PRIVATE lanes_app lanes_fuzz_targets GTest::gtest GTest::gtest_main OpenEXR::OpenEXR)
target_compile_definitions(lanes_tests PRIVATE
  LANES_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  LANES_BINARY="$<TARGET_FILE:lanes>")
add_dependencies(lanes_tests lanes)
if(MPI_CXX_FOUND)
  target_compile_definitions(lanes_tests PRIVATE LANES_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
include(GoogleTest)
gtest_discover_tests(lanes_tests DISCOVERY_TIMEOUT 60)

file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cc)
list(FILTER bench_srcs EXCLUDE REGEX "mpi_pingpong\\.cc$")
# The point-to-point costs the distributed render's model is checked against (bench/mpi_scaling.py).
if(MPI_CXX_FOUND)
  add_executable(lanes_mpi_pingpong bench/mpi_pingpong.cc)
  target_link_libraries(lanes_mpi_pingpong PRIVATE MPI::MPI_CXX)
  target_include_directories(lanes_mpi_pingpong PRIVATE ${CMAKE_SOURCE_DIR}/src)
endif()
# The benchmark binary is a timing tool: a sanitizer build skips it (its checks run in the
# test suite as BenchChecks anyway).
if(bench_srcs AND NOT LANES_SANITIZE)
  add_executable(lanes_bench ${bench_srcs})
  target_link_libraries(lanes_bench PRIVATE lanes_harness benchmark::benchmark)
  if(embree_FOUND)
    target_link_libraries(lanes_bench PRIVATE embree)
    target_compile_definitions(lanes_bench PRIVATE LANES_HAVE_EMBREE=1)
  endif()
endif()

if(LANES_SANITIZE)
  foreach(target lanes_core lanes_geometry lanes_accel lanes_io lanes_scene lanes_render lanes_harness lanes_app
                 lanes_fuzz_targets lanes lanes_make_default_scene lanes_tests ${lanes_fuzzers})
    target_compile_options(${target} PRIVATE ${lanes_ubsan})
  endforeach()
endif()
