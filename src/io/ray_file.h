#pragma once
// Ray and hit files: a ray set saved once and traced by any kernel (or another renderer), and
// the hits it produced, so results can be compared across kernels, widths and machines.
//
// Both are little endian with a 32-byte header:
//   char magic[4] ("RAYS" or "HITS"), u32 version (1), u32 kind (RayKind), u32 count,
//   u32 width, u32 height, u32 0, u32 0
// then `count` records. A .rays record is f32 ox, oy, oz, dx, dy, dz, tnear, tfar (valid iff
// tfar >= tnear). A .hits record is f32 t, u32 prim: a miss is t = +inf, prim = 0xFFFFFFFF;
// for shadow rays prim is 1 if occluded else 0 (and t is +inf: an any-hit query has no
// distance). prim is the triangle's index in the OBJ's face order after triangulation.
// width x height is the image the rays came from (count = width * height), or 0 x 0 for a
// set with no image layout.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/ray_batch.h"

namespace lanes {

/// What a ray set is for; the numbers are the file's `kind` field.
enum class RayKind : uint32_t { kPrimary = 0, kShadow = 1, kDiffuse = 2 };

/// "primary", "shadow", "diffuse"; false (and *out untouched) for anything else.
bool ParseRayKind(const std::string& name, RayKind* out);
const char* RayKindName(RayKind kind);

/// Shadow rays ask the any-hit question; the others the closest-hit one.
inline bool IsOcclusionKind(RayKind kind) { return kind == RayKind::kShadow; }

/// The contents of a .rays file.
struct RayFile {
  RayKind kind = RayKind::kPrimary;
  uint32_t width = 0, height = 0;
  RayBatch rays;
};

/// The contents of a .hits file: one (t, prim) per ray of the matching .rays file.
struct HitFile {
  RayKind kind = RayKind::kPrimary;
  uint32_t width = 0, height = 0;
  std::vector<float> t;
  std::vector<uint32_t> prim;

  size_t size() const { return t.size(); }
};

/// Writes through a temporary file in the same directory and a rename, so a failure never
/// leaves a partial file under `path`. Throws Error naming the file.
void WriteRayFile(const std::string& path, const RayFile& file);
void WriteHitFile(const std::string& path, const HitFile& file);

/// Reads and validates a whole file. Throws Error naming the file for a missing or unreadable
/// file, a bad magic, version, kind or reserved field, a width x height that is not the count,
/// or a size that does not match the count (checked before anything is allocated, so a
/// corrupt count cannot ask for gigabytes).
RayFile ReadRayFile(const std::string& path);
HitFile ReadHitFile(const std::string& path);

/// The same checks and decoding on a whole file already in memory; `path` only names the
/// source in messages. The fuzzer and the regression tests call these.
RayFile ParseRayFile(std::span<const unsigned char> bytes, const std::string& path);
HitFile ParseHitFile(std::span<const unsigned char> bytes, const std::string& path);

}  // namespace lanes
