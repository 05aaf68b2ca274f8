#pragma once
// The bodies of the fuzz targets, as plain functions: the libFuzzer mains in fuzz/*_fuzzer.cc
// call them, and tests/fuzz_regression_test.cc feeds them every checked-in seed and crash
// reproducer in the normal build, so a fixed bug stays fixed without a clang toolchain.
//
// Contract of each: any input returns normally. Bad input is expected and its lanes::Error is
// swallowed; a crash, a sanitizer report, a hang, or an answer that disagrees with the
// brute-force reference (LANES_CHECK, which aborts) is a bug.

#include <cstddef>
#include <cstdint>
#include <span>

namespace lanes::fuzz {

/// Parses `data` as a scene file (ParseSceneText) and, when it is a <scene>, assembles it
/// (AssembleScene), as if it sat in fuzz/data/ beside a small mesh (quad.obj), so relative
/// mesh names resolve there. A scene that assembles and asks for at most a few thousand
/// samples is also built and rendered, single-threaded.
void FuzzSceneXml(std::span<const uint8_t> data);

/// Loads `data` as OBJ text (LoadObjText). A mesh that loads and is small is built into each
/// BVH width and traced with a few rays through every kernel, against brute force.
void FuzzObj(std::span<const uint8_t> data);

/// Loads `data` as a PLY file (LoadPlyBytes); a mesh that loads is checked as FuzzObj's are,
/// and loaded again with its attributes, which must fit it.
void FuzzPly(std::span<const uint8_t> data);

/// Loads shapes 0 and 1 of `data` as a Mitsuba .serialized file (LoadSerializedBytes); each
/// mesh that loads is checked as FuzzObj's are.
void FuzzSerialized(std::span<const uint8_t> data);

/// Parses `data` as a .rays and as a .hits file (ParseRayFile, ParseHitFile). Rays that parse
/// (at most a few hundred) are traced through every kernel and BVH width against a fixed
/// small scene and must agree with brute force, whatever NaN, Inf or zero they hold.
void FuzzRayFiles(std::span<const uint8_t> data);

}  // namespace lanes::fuzz
