// The SIMD table's outputs, declared in simd_table.h: the text table, the CSV, and the command
// that draws the CSV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>

#include "core/atomic_file.h"
#include "core/group_digits.h"
#include "harness/simd_table.h"

namespace lanes {
namespace {

constexpr RayKind kKinds[] = {RayKind::kPrimary, RayKind::kShadow, RayKind::kDiffuse};

std::string Format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

/// `text` as one word for a POSIX shell: in single quotes, each ' written as '\''.
std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

std::string FormatSimdTable(const SimdTable& table) {
  const std::vector<TraceKernel> kernels = AllTraceKernels(false);
  std::string out = "SIMD width comparison: " + table.mesh + " (" + GroupDigits(table.triangles) + " triangles), " +
                    std::to_string(table.width) + "x" + std::to_string(table.height) + " rays per kind, BVH width " +
                    std::to_string(table.bvh_width) + ", " + std::to_string(table.threads) + " threads\n";
  auto header = [&](const char* what) {
    std::string h = std::string(what) + "\n" + "kind     target    lanes";
    for (TraceKernel k : kernels) {
      char cell[32];
      std::snprintf(cell, sizeof cell, "%16s", TraceKernelName(k));
      h += cell;
    }
    return h + "\n";
  };
  auto row_prefix = [](const char* kind, const std::string& target, const std::string& lanes) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%-8s %-9s %5s", kind, target.c_str(), lanes.c_str());
    return std::string(buf);
  };
  auto find = [&](RayKind kind, const std::string& target, TraceKernel kernel) -> const SimdTableRow* {
    for (const SimdTableRow& r : table.rows)
      if (r.kind == kind && r.target == target && r.kernel == kernel) return &r;
    return nullptr;
  };
  std::vector<std::string> targets;
  for (const SimdTableRow& r : table.rows)
    if (std::find(targets.begin(), targets.end(), r.target) == targets.end()) targets.push_back(r.target);
  bool have_embree = false;
  for (const SimdTableRow& r : table.rows) have_embree |= std::isfinite(r.embree_mrays_per_s);

  // A target's line for one ray kind, a cell per kernel; empty where it has no rows.
  auto target_line = [&](RayKind kind, const std::string& target,
                         const std::function<std::string(const SimdTableRow*)>& cell) {
    const SimdTableRow* first = find(kind, target, kernels[0]);
    if (!first) return std::string();
    std::string line = row_prefix(RayKindName(kind), target, std::to_string(first->lanes));
    for (TraceKernel k : kernels) line += cell(find(kind, target, k));
    return line + "\n";
  };
  auto speed_cell = [](const SimdTableRow* r) {
    char cell[32];
    if (r) std::snprintf(cell, sizeof cell, "%9.2f %5.2fx", r->mrays_per_s, r->speedup_vs_scalar);
    else std::snprintf(cell, sizeof cell, "%16s", "-");
    return std::string(cell);
  };
  auto ratio_cell = [](const SimdTableRow* r) {
    char cell[32];
    std::snprintf(cell, sizeof cell, "%15.2fx", r ? r->vs_embree : 0.0);
    return std::string(cell);
  };

  out += header("Mrays/s (speed-up over scalar)");
  for (RayKind kind : kKinds) {
    for (const std::string& target : targets) out += target_line(kind, target, speed_cell);
    if (have_embree) {
      out += row_prefix(RayKindName(kind), "embree", "-");
      for (TraceKernel k : kernels) {
        const SimdTableRow* r = find(kind, targets.empty() ? "" : targets[0], k);
        char cell[32];
        std::snprintf(cell, sizeof cell, "%9.2f %6s", r ? r->embree_mrays_per_s : 0.0, "");
        out += cell;
      }
      out += "\n";
    }
  }
  if (have_embree) {
    out += "\n" + header("lanes / Embree (speed ratio, > 1: lanes is faster)");
    for (RayKind kind : kKinds)
      for (const std::string& target : targets) out += target_line(kind, target, ratio_cell);
  }
  for (const std::string& note : table.embree_notes) out += "  " + note + "\n";
  return out;
}

void WriteSimdCsv(const std::string& path, const SimdTable& table) {
  std::string csv = "kind,target,hwy_target,lanes,kernel,mrays_per_s,speedup_vs_scalar,embree_mrays_per_s,vs_embree\n";
  auto number = [](double v) { return std::isfinite(v) ? Format("%.4f", v) : std::string(); };
  for (const SimdTableRow& r : table.rows) {
    csv += std::string(RayKindName(r.kind)) + "," + r.target + "," + r.target_name + "," + std::to_string(r.lanes) +
           "," + TraceKernelName(r.kernel) + "," + number(r.mrays_per_s) + "," + number(r.speedup_vs_scalar) + "," +
           number(r.embree_mrays_per_s) + "," + number(r.vs_embree) + "\n";
  }
  WriteFileAtomically(path, [&](std::ostream& out) { return bool(out << csv); });
}

std::string SimdPlotCommand(const std::string& csv_path, const SimdTable& table) {
  const std::string title = "trace speed by simd target: " + table.mesh + ", " + GroupDigits(table.triangles) +
                            " triangles, bvh" + std::to_string(table.bvh_width) + ", " +
                            std::to_string(table.threads) + " threads";
  return "/usr/bin/python3 tools/plot_simd.py " + ShellQuote(csv_path) + " --title " + ShellQuote(title);
}

}  // namespace lanes
