#pragma once
// The EXR layers of a render beyond R, G, B: the AOVs asked for, an rgba film's alpha and a
// moment integrator's moments, named as lanes and Mitsuba 3 name them.

#include <vector>

#include "io/image_io.h"
#include "render/renderer.h"

namespace lanes {

/// The layers of `result`, in this order: albedo (R, G, B), normal (X, Y, Z), depth (Z, or
/// names.depth_channel) when `aovs` asks for them, named by `names`; A (the unnamed layer) for an rgba film; and for a moment integrator
/// labelled L, Mitsuba's "L.R/G/B" (the first moment: the image itself), "m2_L.R/G/B" (the
/// second) and lanes' "var_L.R/G/B" = m2 − m1². Moves the AOVs and moments out of result
/// (result->rgb stays).
std::vector<ImageLayer> TakeResultLayers(RenderResult* result, const AovRequest& aovs,
                                         const AovNames& names = AovNames());

}  // namespace lanes
