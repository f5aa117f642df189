#pragma once
// Where the renderer's meshes end (SurfaceVolume::mesh, surface/level_set.h).

#include <array>
#include <cstdio>
#include <string>

namespace vslsph {

/// Faces of a box at which SurfaceVolume::mesh cuts the liquid off, closed by
/// a cap at the face. The surface stage carries the liquid into the solids it
/// rests on (SolidContact), so that a renderer sees one face where water meets
/// a drawn wall; where a domain face is drawn as nothing (a cut-away wall, the
/// open top) that part would show as a strip of water outside the box (issue
/// 9). Face order: -x, +x, -y, +y, -z, +z; each cut lies outset_m[f] outside
/// its face (m, >= 0: beside a zero-thickness glass pane the water must reach
/// past it by more than a ray offset).
struct BoxCut {
  std::array<double, 3> lo_m{}, hi_m{};
  std::array<bool, 6> faces{};
  std::array<double, 6> outset_m{};
  bool any() const {
    for (bool f : faces)
      if (f) return true;
    return false;
  }
  /// One line that tells two cuts apart ("none" when nothing is cut): the
  /// surface stage writes it into each mesh's PLY header (comment vslsph_cut),
  /// so that a mesh cut for other walls or another camera counts as stale.
  std::string tag() const {
    if (!any()) return "none";
    std::string t;
    for (int f = 0; f < 6; ++f) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s%c%.6g", f ? " " : "", faces[f] ? '+' : '-', faces[f] ? outset_m[f] : 0.0);
      t += buf;
    }
    for (int a = 0; a < 3; ++a) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " %.6g:%.6g", lo_m[a], hi_m[a]);
      t += buf;
    }
    return t;
  }
};

}  // namespace vslsph
