#pragma once
// PixelWindow lives in core (core/pixel_window.h) since the image files place crops with it
// too; this header keeps the render layer's includes as they were.

#include "core/pixel_window.h"
