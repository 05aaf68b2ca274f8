#pragma once
// What distinguishes Nori's direct-lighting and path-tracing integrators: which sampling
// strategies they use and how the two are combined. One wavefront engine runs them all.

#include <memory>
#include <string>

#include "core/error.h"

namespace lanes {

class Integrator;
class PropertyList;

/// How emission reached by a BSDF-sampled ray (or the camera ray) is counted.
enum class EmissionWeighting {
  kAlways,          ///< BSDF sampling only: count every emitter hit
  kAfterDeltaOnly,  ///< emitter sampling only: count hits after the camera or a delta lobe
  kMis,             ///< both, combined with the power heuristic (Veach 1997, ch. 9)
};

struct PathStrategy {
  std::string name;
  bool emitter_sampling = true;  ///< next-event estimation at every non-delta vertex
  EmissionWeighting emission = EmissionWeighting::kMis;
  /// The longest path, in segments (1: emitters seen directly; 2: direct lighting); < 0: no limit.
  int max_depth = -1;
  /// False for direct_ems: no BSDF-sampled segment at all (Nori's direct_ems stops at the first hit).
  bool bsdf_continuation = true;
  /// Whitted-style: at a non-delta vertex, sample the emitters and stop; follow delta lobes only.
  bool delta_continuation_only = false;
  /// Russian roulette starts after this many segments (Nori: 3).
  int roulette_depth = 3;
  /// Mitsuba's hide_emitters: the camera's own rays gather no emission (emitters seen
  /// directly are black), later segments do.
  bool hide_emitters = false;
  /// Emitter and BSDF samples at every surface vertex (Mitsuba's direct: emitter_samples,
  /// bsdf_samples). Each estimate weighs 1/count; MIS weighs the densities by the counts. The
  /// BSDF samples all go on, so a path with more than one branches (the direct strategy stops
  /// at the next vertex anyway).
  int emitter_samples = 1;
  int bsdf_samples = 1;
};

/// The strategy for a Nori integrator type (direct, direct_ems, direct_mats, direct_mis,
/// whitted, path_simple, path, path_mats, path_ems, path_mis, mipath), or false if type is not one.
/// Reads `maxDepth` (path family and whitted) from props; throws Error for a bad value.
bool PathStrategyFor(const std::string& type, const PropertyList& props, PathStrategy* out);

/// The wavefront integrator running `strategy`.
std::unique_ptr<Integrator> MakePathIntegrator(const PathStrategy& strategy);

}  // namespace lanes
