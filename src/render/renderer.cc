#include "render/renderer.h"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <atomic>
#include <mutex>

#include "core/timer.h"
#include "render/assembly/scene.h"
#include "render/frame_render.h"
#include "render/integrators/particle_tracer.h"

namespace lanes {

RenderResult Render(const Scene& scene, const RenderOptions& options) {
  // The particle tracer splats light paths anywhere on the film: no tiles of camera rays.
  if (const auto* ptracer = dynamic_cast<const ParticleTracer*>(scene.integrator.get()))
    return ptracer->RenderFrame(scene, options);
  Timer timer;
  FrameRender frame(scene, options);
  const int tile_count = frame.tile_count();
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;
  tbb::parallel_for(0, tile_count, [&](int i) {
    RenderedTile tile = frame.RenderTile(i);
    if (!tile.complete) cancelled = true;
    frame.Merge(i, std::move(tile));
    if (options.progress && !cancelled) {  // after a cancel, skipped tiles are not progress
      std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(double(frame.merged_tiles()) / tile_count);
    }
  }, tbb::simple_partitioner());
  return frame.Resolve(cancelled, timer.Milliseconds());
}

}  // namespace lanes
