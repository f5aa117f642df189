#pragma once
// Where the renderer's meshes end (SurfaceVolume::mesh, surface/level_set.h).

#include <array>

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
};

}  // namespace vslsph
