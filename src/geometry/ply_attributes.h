#pragma once
// Inside the PLY reader: which extra vertex and face properties become mesh attributes, and
// how their values are converted, as Mitsuba 3's ply plugin defines both.

#include <string>
#include <vector>

#include "geometry/mesh_soa.h"
#include "geometry/ply_header.h"

namespace lanes::ply {

/// One property of an element that fills one channel of a mesh attribute.
struct AttributeSource {
  int property = -1;       ///< index into the element's properties
  uint32_t attribute = 0;  ///< index into MeshSoA::attributes
  uint32_t channel = 0;
};

/// Groups `element`'s scalar properties (those not marked in `reserved`, lists never) into
/// attributes appended to *attributes (values left empty), with the properties that fill them
/// in *sources. Mitsuba 3's rules: r, g, b (or red, green, blue) with an optional a (alpha)
/// make "<kind>_color"; otherwise consecutive properties <prefix>_<c> whose suffixes run
/// x y z w, r g b a, 0 1 2 3 or 1 2 3 4 make "<kind>_<prefix>" ("<kind>_<prefix>_color" for
/// r g b), of 1 or 3 channels, where <kind> is "face" for per_face and "vertex" otherwise.
/// Properties that fit no group are skipped with a warning naming `path`, as Mitsuba warns.
void FindAttributes(const PlyElement& element, bool per_face, const std::vector<bool>& reserved,
                    const std::string& path, std::vector<MeshAttribute>* attributes,
                    std::vector<AttributeSource>* sources);

/// A property value as an attribute value: a float as it is; an integer divided by its
/// type's largest value and then decoded from sRGB (Mitsuba flags every integer PLY property
/// as normalised and gamma-encoded).
float AttributeValue(double raw, PlyType type);

}  // namespace lanes::ply
