#pragma once
// Mitsuba 3's `moment` integrator: the nested integrator's image, and beside it, per pixel,
// the first and second moments of its samples (filtered like the image) and their variance,
// as the extra EXR layers Mitsuba's test suite reads to judge convergence.

#include <memory>
#include <string>

#include "render/integrators/integrator.h"

namespace lanes {

/// Forwards everything to the nested integrator; the frame render sees this type and splats
/// each sample's squared radiance into a second film (RenderResult::moment2). Mitsuba names
/// the layers "<label>.R" etc. for the first moment and "m2_<label>.R" for the second (in
/// XYZ there; lanes renders RGB, so R, G, B); lanes adds "var_<label>.R" = m2 − m1².
class MomentIntegrator final : public Integrator {
 public:
  /// label: the nested integrator's name in the layers (Mitsuba: its id in the scene file).
  MomentIntegrator(std::unique_ptr<Integrator> nested, std::string label);

  const char* name() const override { return "moment"; }
  const Integrator& nested() const { return *nested_; }
  const std::string& label() const { return label_; }

  void Preprocess(const Scene& scene, const RankGroup& ranks) override { nested_->Preprocess(scene, ranks); }
  std::unique_ptr<IntegratorScratch> NewScratch() const override { return nested_->NewScratch(); }
  uint64_t Li(const Scene& scene, const RayBatch& rays, const TraceOptions& camera_trace, std::span<SampleStream> samples,
              IntegratorScratch& scratch, std::span<Vec3> radiance) const override {
    return nested_->Li(scene, rays, camera_trace, samples, scratch, radiance);
  }

 private:
  std::unique_ptr<Integrator> nested_;
  std::string label_;
};

}  // namespace lanes
