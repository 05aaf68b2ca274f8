#pragma once
// The check every rank passes after loading the scene: all loaded it, and all loaded the same
// bytes. A bad scene on one node, or a stale copy of it, ends the job on every rank with one
// message from rank 0 instead of a hang or an image mixed from two scenes.

#include <cstdint>
#include <string>

#include "distributed/mpi_world.h"

namespace lanes {

/// A collective. `my_error` is this rank's failure (empty when it loaded), `input_hash` its
/// Scene::input_hash. Returns, on every rank, "" when all ranks loaded the same scene, else
/// the message rank 0 prints: each failure with its ranks, or the ranks whose scene differs.
std::string RankDisagreement(const MpiWorld& world, const std::string& my_error, uint64_t input_hash);

}  // namespace lanes
