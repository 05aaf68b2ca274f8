#pragma once
// What a scene asks of its sampler: the kind, the sample count and the per-kind options, as
// plain data (Mitsuba 3's sampler plugins and Nori's <sampler> both map onto it).

#include <cstdint>
#include <optional>
#include <string>

namespace lanes {

/// The sampler families. Independent is Nori's and Mitsuba's `independent`; the next four are
/// Mitsuba 3's plugins of the same names; zsobol is pbrt-v4's ZSobolSampler.
enum class SamplerKind { kIndependent, kStratified, kMultijitter, kOrthogonal, kLdsampler, kZSobol };

/// A sampler's settings. MakeSampler (sampler.h) rounds sample_count to what the kind's
/// pattern needs, as Mitsuba does; a render then takes that many samples per pixel.
struct SamplerDesc {
  SamplerKind kind = SamplerKind::kIndependent;
  int sample_count = 1;  ///< samples per pixel asked for (Nori sampleCount, Mitsuba sample_count)
  uint64_t seed = 0;     ///< Mitsuba's seed offset, added to the render's seed
  bool jitter = true;    ///< stratified, multijitter, orthogonal: random offset in the stratum (else its centre)
  int strength = 2;      ///< orthogonal: the orthogonal array's strength t (2 or more; count p^t)
};

/// The kind named `name` (Mitsuba's names, plus "zsobol"); nullopt for any other name.
std::optional<SamplerKind> ParseSamplerKind(const std::string& name);
/// The name ParseSamplerKind reads back.
const char* SamplerKindName(SamplerKind kind);
/// Every kind's name, comma-separated, for error messages.
const char* SamplerKindNames();

}  // namespace lanes
