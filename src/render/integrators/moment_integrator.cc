#include "render/integrators/moment_integrator.h"

#include <utility>

namespace lanes {

MomentIntegrator::MomentIntegrator(std::unique_ptr<Integrator> nested, std::string label)
    : nested_(std::move(nested)), label_(std::move(label)) {
  LANES_CHECK(nested_ && "a moment integrator needs a nested integrator");
}

}  // namespace lanes
