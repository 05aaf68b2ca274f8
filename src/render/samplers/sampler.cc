// The sampler factory and the kinds' names.

#include "render/samplers/sampler.h"

#include <string>

#include "core/error.h"

namespace lanes {
namespace {

struct KindName {
  SamplerKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {SamplerKind::kIndependent, "independent"}, {SamplerKind::kStratified, "stratified"},
    {SamplerKind::kMultijitter, "multijitter"}, {SamplerKind::kOrthogonal, "orthogonal"},
    {SamplerKind::kLdsampler, "ldsampler"},     {SamplerKind::kZSobol, "zsobol"},
};

}  // namespace

std::optional<SamplerKind> ParseSamplerKind(const std::string& name) {
  for (const KindName& k : kKindNames)
    if (name == k.name) return k.kind;
  return std::nullopt;
}

const char* SamplerKindName(SamplerKind kind) {
  for (const KindName& k : kKindNames)
    if (kind == k.kind) return k.name;
  return "?";
}

const char* SamplerKindNames() { return "independent, stratified, multijitter, orthogonal, ldsampler, zsobol"; }

std::unique_ptr<Sampler> MakeSampler(const SamplerDesc& desc, SamplerFrame frame) {
  if (desc.sample_count < 1) throw Error("sampler: sample count must be at least 1, got " + std::to_string(desc.sample_count));
  switch (desc.kind) {
    case SamplerKind::kIndependent: return MakeIndependentSampler(desc.sample_count);
    case SamplerKind::kStratified: return MakeStratifiedSampler(desc.sample_count, desc.jitter);
    case SamplerKind::kMultijitter: return MakeMultijitterSampler(desc.sample_count, desc.jitter);
    case SamplerKind::kOrthogonal: return MakeOrthogonalSampler(desc.sample_count, desc.strength, desc.jitter);
    case SamplerKind::kLdsampler: return MakeLdSampler(desc.sample_count);
    case SamplerKind::kZSobol: return MakeZSobolSampler(desc.sample_count, frame);
  }
  throw Error("sampler: unknown kind");
}

}  // namespace lanes
