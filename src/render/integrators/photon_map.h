#pragma once
// Photons stored for density estimation in a uniform grid whose cells are a fraction of the
// lookup radius, sorted so that each row of cells along x is one contiguous run of photons:
// a lookup visits the rows the query sphere crosses (one hash probe each) and, in each row,
// the one run of photons between the sphere's x extent there. The photons are kept as
// structure of arrays, which the vectorised range scans (simd/photon_gather.h) read.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "simd/photon_gather.h"

namespace lanes {

struct Photon {
  Vec3 p;       ///< where it landed
  Vec3 wi;      ///< unit direction back toward where it came from
  Vec3 power;   ///< flux it carries
};

class PhotonMap {
 public:
  /// Grid cells per lookup radius, unless the constructor is told otherwise: smaller cells
  /// scan fewer photons outside the sphere and probe more rows (docs/performance.md, "Photon
  /// gather", measures the choice).
  static constexpr int kDefaultCellsPerRadius = 1;

  /// Takes the photons (their order decides only the order within a cell) and a radius > 0.
  explicit PhotonMap(std::vector<Photon> photons, float radius, int cells_per_radius = kDefaultCellsPerRadius);

  float radius() const { return radius_; }
  size_t size() const { return count_; }
  /// The stored photons, in the map's order; run indices refer to it.
  const PhotonArrays& arrays() const { return arrays_; }
  Photon Get(uint32_t i) const;

  /// Calls visit(begin, end) for runs of stored photons that together hold every photon
  /// within the radius of x (and others near it): each photon in at most one run.
  template <typename VisitRun>
  void ForEachRunNear(Vec3 x, VisitRun&& visit) const;

  /// Calls visit(photon) for every photon within the radius of x, each exactly once.
  template <typename Visit>
  void ForEachNear(Vec3 x, Visit&& visit) const;

 private:
  struct Cell {
    int32_t ix;      ///< the cell's x index
    uint32_t begin;  ///< its first photon; the next cell's begin ends it
  };
  struct Row {
    uint64_t key = ~uint64_t(0);  ///< iy | iz << 21; all ones marks an empty slot
    uint32_t first = 0, end = 0;  ///< its cells in cells_
  };
  const Row* FindRow(uint64_t key) const;
  /// The run of the row (iy, iz) covering x indices [ix0, ix1], as photon indices.
  bool RowRun(int64_t iy, int64_t iz, int64_t ix0, int64_t ix1, uint32_t* begin, uint32_t* end) const;
  /// The cell index range [lo, hi] along one axis that coordinate range [a, b] touches, clamped
  /// to the grid; false if it misses the grid.
  bool AxisSpan(int axis, double a, double b, int64_t* lo, int64_t* hi) const;

  size_t count_ = 0;
  float radius_;
  std::vector<float> x_, y_, z_, wx_, wy_, wz_, r_, g_, b_;
  PhotonArrays arrays_;
  std::vector<Cell> cells_;  ///< all cells, row by row, ix ascending; one sentinel at the end
  std::vector<Row> rows_;    ///< open-addressing table, size a power of two
  double origin_[3] = {0, 0, 0};
  double cell_ = 1, inv_cell_ = 1;
  int64_t extent_[3] = {0, 0, 0};  ///< cells along each axis
};

template <typename VisitRun>
void PhotonMap::ForEachRunNear(Vec3 x, VisitRun&& visit) const {
  if (count_ == 0) return;
  // Rows are pruned against a sphere a hair wider than the radius, so that rounding in the
  // cell bounds never drops a photon the exact test would keep.
  const double r = radius_, r2 = r * r * (1 + 1e-5);
  int64_t y0, y1, z0, z1;
  if (!AxisSpan(1, double(x.y) - r, double(x.y) + r, &y0, &y1)) return;
  if (!AxisSpan(2, double(x.z) - r, double(x.z) + r, &z0, &z1)) return;
  // A slab's distance from the query coordinate: 0 inside, else to its nearer face.
  auto slab_distance = [this](int axis, double c, int64_t i) {
    const double lo = origin_[axis] + double(i) * cell_, hi = lo + cell_;
    return c < lo ? lo - c : (c > hi ? c - hi : 0.0);
  };
  for (int64_t iz = z0; iz <= z1; ++iz) {
    const double dz = slab_distance(2, x.z, iz);
    for (int64_t iy = y0; iy <= y1; ++iy) {
      const double dy = slab_distance(1, x.y, iy);
      const double left = r2 - dy * dy - dz * dz;
      if (left < 0) continue;
      // The sphere's half-width along x over this row, widened a hair for rounding: the
      // exact distance test of each photon decides, so erring wide costs only a few tests.
      const double half = std::sqrt(left) + 1e-6 * r;
      int64_t x0, x1;
      uint32_t begin, end;
      if (AxisSpan(0, double(x.x) - half, double(x.x) + half, &x0, &x1) && RowRun(iy, iz, x0, x1, &begin, &end))
        visit(begin, end);
    }
  }
}

template <typename Visit>
void PhotonMap::ForEachNear(Vec3 x, Visit&& visit) const {
  const float r2 = radius_ * radius_;
  ForEachRunNear(x, [&](uint32_t begin, uint32_t end) {
    for (uint32_t i = begin; i < end; ++i) {
      const float dx = x_[i] - x.x, dy = y_[i] - x.y, dz = z_[i] - x.z;
      if (dx * dx + dy * dy + dz * dz <= r2) visit(Get(i));
    }
  });
}

}  // namespace lanes
