#pragma once
// File conventions shared by the render, preview and video stages:
//   <out>/mesh/mesh_NNNN.ply         input of render (from the surface stage)
//   <out>/particles/particles_NNNN.vdb  input of preview (from simulate)
//   <out>/frames/frame_NNNN.png      render output
//   <out>/preview/preview_NNNN.png   preview output
//   <out>/<scene>.mp4, <out>/<scene>_preview.mp4   video output

#include <string>
#include <vector>

namespace vslsph::render {

/// True if `output` exists and is no older than every existing file in `inputs`.
bool output_up_to_date(const std::string& output, const std::vector<std::string>& inputs);
bool file_exists(const std::string& path);

/// The frame range to process: [first, last] clipped to 1..frame_count;
/// last < 0 means frame_count. Throws InputError-like std::invalid_argument on an empty range.
void resolve_frame_range(int frame_count, int* first, int* last);

}  // namespace vslsph::render
