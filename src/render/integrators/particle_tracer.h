#pragma once
// Mitsuba 3's `ptracer`: the particle tracer. Light paths leave the emitters; every
// non-specular vertex is connected to the camera and its contribution splatted to the film
// where it projects; emitters the camera sees directly come from emitter samples taken from
// the camera's position. The image depends on the scene, spp and seed alone: light paths go
// in fixed units whose splats are added to the film in unit order, whatever the thread count.

#include <memory>

#include "render/integrators/integrator.h"
#include "render/renderer.h"

namespace lanes {

/// Mitsuba's ptracer parameters.
struct ParticleTracerOptions {
  /// The longest path counted, in segments from the camera (−1: no limit; 1: the emitters
  /// the camera sees; 2: direct illumination).
  int max_depth = -1;
  /// Light path vertices from this depth on are kept by Russian roulette.
  int rr_depth = 5;
  /// Leave out emitters the camera sees directly.
  bool hide_emitters = false;
};

/// The particle tracer as the scene's integrator: Render() (renderer.h) sees it and calls
/// RenderFrame instead of rendering tiles of camera rays; Li is not used (it throws Error).
class ParticleTracer final : public Integrator {
 public:
  explicit ParticleTracer(const ParticleTracerOptions& options) : options_(options) {}
  const char* name() const override { return "ptracer"; }
  const ParticleTracerOptions& options() const { return options_; }

  std::unique_ptr<IntegratorScratch> NewScratch() const override { return std::make_unique<IntegratorScratch>(); }
  uint64_t Li(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace, std::span<SampleStream> samples,
              IntegratorScratch& scratch, std::span<Vec3> radiance) const override;

  /// Traces spp·W·H light paths (spp from options, else the scene's) and returns the image of
  /// the crop (options.crop, else the film's). The camera must be a perspective camera.
  /// Splats are weighted by the scene's filter, normalised over each splat's footprint (as
  /// Mitsuba's splatting film); with a box filter a splat lands in its pixel alone.
  /// The film's pixel format and AOVs do not apply: rgba gives no alpha; AOVs, and another
  /// camera kind or a crop outside the frame, are an Error.
  RenderResult RenderFrame(const Scene& scene, const RenderOptions& options) const;

 private:
  ParticleTracerOptions options_;
};

}  // namespace lanes
