#include "render/integrators/photon_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/radix_sort.h"

namespace lanes {
namespace {

// Cell indices take 21 bits per axis in the sort key (x lowest, so a row is contiguous).
constexpr int kAxisBits = 21;
constexpr int64_t kMaxCellsPerAxis = (int64_t(1) << kAxisBits) - 1;

uint64_t HashRow(uint64_t key) { return key * 0x9E3779B97F4A7C15ull; }

}  // namespace

PhotonMap::PhotonMap(std::vector<Photon> photons, float radius, int cells_per_radius)
    : count_(photons.size()), radius_(radius) {
  LANES_CHECK(radius > 0 && std::isfinite(radius) && cells_per_radius >= 1);
  LANES_CHECK(photons.size() < (size_t(1) << 32) - 1);
  const size_t n = photons.size();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -lo[a];
  }
  for (const Photon& ph : photons)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(ph.p[a]));
      hi[a] = std::max(hi[a], double(ph.p[a]));
    }
  // The cell is radius / cells_per_radius unless the photons spread over more cells than the
  // key holds; a larger cell only makes lookups scan more.
  double cell = double(radius) / cells_per_radius;
  for (int a = 0; a < 3 && n > 0; ++a) cell = std::max(cell, (hi[a] - lo[a]) / double(kMaxCellsPerAxis - 1));
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  std::vector<uint64_t> keys(n);
  for (int a = 0; a < 3; ++a) {
    origin_[a] = n > 0 ? lo[a] : 0.0;
    extent_[a] = n > 0 ? std::min<int64_t>(int64_t((hi[a] - lo[a]) * inv_cell_) + 1, kMaxCellsPerAxis) : 0;
  }
  auto index_of = [&](int a, float c) {
    return std::clamp<int64_t>(int64_t(std::floor((double(c) - origin_[a]) * inv_cell_)), 0, extent_[a] - 1);
  };
  for (size_t i = 0; i < n; ++i) {
    const Vec3 p = photons[i].p;
    keys[i] = uint64_t(index_of(0, p.x)) | uint64_t(index_of(1, p.y)) << kAxisBits |
              uint64_t(index_of(2, p.z)) << (2 * kAxisBits);
  }
  std::vector<uint32_t> order;
  SortIndicesByKey(keys, &order);

  for (auto* v : {&x_, &y_, &z_, &wx_, &wy_, &wz_, &r_, &g_, &b_}) v->resize(n);
  for (size_t j = 0; j < n; ++j) {
    const Photon& ph = photons[order[j]];
    x_[j] = ph.p.x, y_[j] = ph.p.y, z_[j] = ph.p.z;
    wx_[j] = ph.wi.x, wy_[j] = ph.wi.y, wz_[j] = ph.wi.z;
    r_[j] = ph.power.x, g_[j] = ph.power.y, b_[j] = ph.power.z;
  }
  arrays_ = PhotonArrays{x_.data(), y_.data(), z_.data(), wx_.data(), wy_.data(), wz_.data(),
                         r_.data(), g_.data(), b_.data()};

  // Cells and rows from the sorted keys.
  std::vector<Row> rows;
  for (size_t j = 0; j < n; ++j) {
    const uint64_t key = keys[order[j]];
    if (j > 0 && key == keys[order[j - 1]]) continue;
    const uint64_t row = key >> kAxisBits;
    if (rows.empty() || rows.back().key != row) {
      if (!rows.empty()) rows.back().end = uint32_t(cells_.size());
      rows.push_back(Row{row, uint32_t(cells_.size()), 0});
    }
    cells_.push_back(Cell{int32_t(key & kMaxCellsPerAxis), uint32_t(j)});
  }
  if (!rows.empty()) rows.back().end = uint32_t(cells_.size());
  cells_.push_back(Cell{std::numeric_limits<int32_t>::max(), uint32_t(n)});  // the sentinel
  size_t slots = 2;
  while (slots < 2 * rows.size()) slots <<= 1;
  rows_.assign(slots, Row{});
  for (const Row& row : rows) {
    size_t s = HashRow(row.key) & (slots - 1);
    while (rows_[s].key != ~uint64_t(0)) s = (s + 1) & (slots - 1);
    rows_[s] = row;
  }
}

Photon PhotonMap::Get(uint32_t i) const {
  return Photon{Vec3(x_[i], y_[i], z_[i]), Vec3(wx_[i], wy_[i], wz_[i]), Vec3(r_[i], g_[i], b_[i])};
}

const PhotonMap::Row* PhotonMap::FindRow(uint64_t key) const {
  const size_t mask = rows_.size() - 1;
  for (size_t s = HashRow(key) & mask;; s = (s + 1) & mask) {
    if (rows_[s].key == key) return &rows_[s];
    if (rows_[s].key == ~uint64_t(0)) return nullptr;
  }
}

bool PhotonMap::RowRun(int64_t iy, int64_t iz, int64_t ix0, int64_t ix1, uint32_t* begin, uint32_t* end) const {
  const Row* row = FindRow(uint64_t(iy) | uint64_t(iz) << kAxisBits);
  if (!row) return false;
  const Cell* first = cells_.data() + row->first;
  const Cell* last = cells_.data() + row->end;
  const Cell* lo = std::lower_bound(first, last, ix0, [](const Cell& c, int64_t v) { return c.ix < v; });
  const Cell* hi = std::upper_bound(lo, last, ix1, [](int64_t v, const Cell& c) { return v < c.ix; });
  if (lo == hi) return false;
  *begin = lo->begin;
  *end = hi->begin;  // the next cell's first photon (the next row's, or the sentinel's)
  return true;
}

bool PhotonMap::AxisSpan(int axis, double a, double b, int64_t* lo, int64_t* hi) const {
  const double fa = std::floor((a - origin_[axis]) * inv_cell_), fb = std::floor((b - origin_[axis]) * inv_cell_);
  if (!(fb >= 0) || !(fa < double(extent_[axis]))) return false;
  *lo = fa < 0 ? 0 : int64_t(fa);
  *hi = fb >= double(extent_[axis]) ? extent_[axis] - 1 : int64_t(fb);
  return true;
}

}  // namespace lanes
