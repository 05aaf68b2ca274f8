#include "geometry/ply_attributes.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>

#include "core/log.h"
#include "core/srgb.h"

namespace lanes::ply {
namespace {

/// Mitsuba's suffix families: character j of entry k is channel k's suffix in family j
/// (x y z w, r g b a, 0 1 2 3, 1 2 3 4).
constexpr const char* kSuffixes[4] = {"xr01", "yg12", "zb23", "wa34"};

double IntegerMax(PlyType type) {
  switch (type) {
    case PlyType::kInt8: return 127.0;
    case PlyType::kUint8: return 255.0;
    case PlyType::kInt16: return 32767.0;
    case PlyType::kUint16: return 65535.0;
    case PlyType::kInt32: return double(std::numeric_limits<int32_t>::max());
    default: return double(std::numeric_limits<uint32_t>::max());
  }
}

class Grouper {
 public:
  Grouper(bool per_face, const std::string& path,
          std::vector<MeshAttribute>* attributes, std::vector<AttributeSource>* sources)
      : kind_(per_face ? "face_" : "vertex_"), per_face_(per_face), path_(path),
        attributes_(attributes), sources_(sources) {}

  void Add(const std::string& name, const std::vector<int>& properties) {
    for (const MeshAttribute& a : *attributes_)
      if (a.name == name) {
        Warn(path_ + ": PLY attribute '" + name + "' appears twice; the second is ignored");
        return;
      }
    MeshAttribute attribute;
    attribute.name = name;
    attribute.channels = uint32_t(properties.size());
    attribute.per_face = per_face_;
    for (size_t c = 0; c < properties.size(); ++c)
      sources_->push_back({properties[c], uint32_t(attributes_->size()), uint32_t(c)});
    attributes_->push_back(std::move(attribute));
  }

  void Ignore(const std::string& what) { Warn(path_ + ": PLY " + what + " is not read as an attribute"); }

  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  bool per_face_;
  const std::string& path_;
  std::vector<MeshAttribute>* attributes_;
  std::vector<AttributeSource>* sources_;
};

}  // namespace

float AttributeValue(double raw, PlyType type) {
  if (!PlyTypeIsInteger(type)) return float(raw);
  return SrgbToLinear(float(raw) * float(1.0 / IntegerMax(type)));
}

void FindAttributes(const PlyElement& element, bool per_face, const std::vector<bool>& reserved,
                    const std::string& path, std::vector<MeshAttribute>* attributes,
                    std::vector<AttributeSource>* sources) {
  Grouper group(per_face, path, attributes, sources);
  const size_t n = element.properties.size();
  // The names Mitsuba sees: red, green, blue (and alpha) become r, g, b (and a) when the file
  // lacks one of r, g, b.
  std::vector<std::string> names(n);
  std::vector<bool> skip(n, false);
  for (size_t i = 0; i < n; ++i) {
    names[i] = element.properties[i].name;
    skip[i] = element.properties[i].is_list || (i < reserved.size() && reserved[i]);
  }
  auto find = [&](const char* name) {
    for (size_t i = 0; i < n; ++i)
      if (!skip[i] && names[i] == name) return int(i);
    return -1;
  };
  if ((find("r") < 0 || find("g") < 0 || find("b") < 0) && find("red") >= 0 && find("green") >= 0 &&
      find("blue") >= 0) {
    for (auto [from, to] : {std::pair{"red", "r"}, {"green", "g"}, {"blue", "b"}, {"alpha", "a"}})
      if (const int i = find(from); i >= 0) names[size_t(i)] = to;
  }
  if (find("r") >= 0 && find("g") >= 0 && find("b") >= 0) {
    std::vector<int> channels = {find("r"), find("g"), find("b")};
    if (find("a") >= 0) channels.push_back(find("a"));
    group.Add(group.kind() + "color", channels);
  }
  for (size_t i = 0; i < n; ++i)
    if (names[i] == "r" || names[i] == "g" || names[i] == "b" || names[i] == "a") skip[i] = true;

  // The rest: runs of <prefix>_<suffix> with one prefix and one suffix family, in file order.
  std::set<std::string> done;  // prefixes already made into an attribute
  std::string prefix;
  int family = -1;
  std::vector<int> run;
  auto flush = [&] {
    if (run.empty()) return;
    if (run.size() != 1 && run.size() != 3) {
      group.Ignore("attribute '" + group.kind() + prefix + "' (" + std::to_string(run.size()) +
                   " properties; an attribute has 1 or 3)");
    } else {
      group.Add(group.kind() + prefix + (family == 1 ? "_color" : ""), run);
      done.insert(prefix);
    }
    run.clear();
  };
  auto skip_prefix = [&](size_t* i, const std::string& p) {
    while (*i + 1 < n && names[*i + 1].rfind(p, 0) == 0) ++*i;
  };
  for (size_t i = 0; i < n; ++i) {
    if (skip[i]) continue;
    const std::string& name = names[i];
    const size_t underscore = name.rfind('_');
    if (underscore == std::string::npos || underscore + 2 != name.size()) {
      flush();
      group.Ignore("property '" + name + "' (not <prefix>_<one-character suffix>)");
      continue;
    }
    const std::string p = name.substr(0, underscore);
    const char suffix = name.back();
    if (!run.empty() && p != prefix) flush();
    if (run.empty()) {
      if (done.count(p)) {
        group.Ignore("property '" + name + "' (prefix '" + p + "' was already used)");
        skip_prefix(&i, p);
        continue;
      }
      const char* first = std::find(kSuffixes[0], kSuffixes[0] + 4, suffix);
      if (first == kSuffixes[0] + 4) {
        group.Ignore("property '" + name + "' (an attribute cannot start with suffix '" + suffix + "')");
        continue;
      }
      family = int(first - kSuffixes[0]);
      prefix = p;
      run.push_back(int(i));
      continue;
    }
    if (run.size() >= 4 || suffix != kSuffixes[run.size()][family]) {
      group.Ignore("attribute '" + group.kind() + prefix + "' (its suffixes do not follow x y z w, r g b a, "
                   "0 1 2 3 or 1 2 3 4)");
      run.clear();
      skip_prefix(&i, p);
      continue;
    }
    run.push_back(int(i));
  }
  flush();
}

}  // namespace lanes::ply
