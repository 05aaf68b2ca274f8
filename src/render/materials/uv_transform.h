#pragma once
// Mitsuba 3's to_uv: a 2D affine map applied to texture coordinates before a bitmap or a
// checkerboard looks them up.

#include "core/transform.h"
#include "core/vec.h"

namespace lanes {

/// uv' = A uv + t, in single precision as Mitsuba keeps it.
struct UvTransform {
  float m[2][3] = {{1, 0, 0}, {0, 1, 0}};  ///< rows (a00 a01 t0), (a10 a11 t1)

  /// A scene's 4x4 <transform> as Mitsuba 3 reads one for a 3x3 parameter: the upper-left
  /// 2x2 and the first two entries of the translation column; the z row and column and the
  /// projective row are ignored.
  static UvTransform FromMatrix(const Matrix4& m4) {
    UvTransform t;
    for (int r = 0; r < 2; ++r) {
      t.m[r][0] = float(m4(r, 0));
      t.m[r][1] = float(m4(r, 1));
      t.m[r][2] = float(m4(r, 3));
    }
    return t;
  }
  /// The transformed coordinates (the identity returns finite uv unchanged).
  Vec2 Apply(Vec2 uv) const {
    return {(m[0][0] * uv.x + m[0][2]) + m[0][1] * uv.y, (m[1][0] * uv.x + m[1][2]) + m[1][1] * uv.y};
  }
};

}  // namespace lanes
