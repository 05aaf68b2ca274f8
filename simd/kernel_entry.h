#pragma once
// The two halves of a kernel translation unit (traverse_single.cc, traverse_packet*.cc,
// traverse_hybrid.cc): the per-target function that foreach_target.h compiles once per
// Highway target, and the one dynamic dispatch to it that the file exports. Internal to simd/.

#include <hwy/highway.h>

/// Defines `void name(const simd_detail::TraceRequest& q)` for the Highway target being
/// compiled, with the statement after `name` as its body.
#define LANES_TRAVERSAL_KERNEL(name, ...)                    \
  HWY_BEFORE_NAMESPACE();                                    \
  namespace lanes {                                          \
  namespace HWY_NAMESPACE {                                  \
  void name(const simd_detail::TraceRequest& q) { __VA_ARGS__; } \
  }                                                          \
  }                                                          \
  HWY_AFTER_NAMESPACE()

/// Exports the per-target `name` and defines simd_detail::entry as its dynamic dispatch
/// (once, under HWY_ONCE).
#define LANES_TRAVERSAL_DISPATCH(name, entry)                              \
  namespace lanes {                                                        \
  HWY_EXPORT(name);                                                        \
  void simd_detail::entry(const TraceRequest& request) {                   \
    HWY_DYNAMIC_DISPATCH(name)(request);                                   \
  }                                                                        \
  }
