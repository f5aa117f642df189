#pragma once
// The video stage: ffmpeg assembles numbered PNG frames into an H.264 mp4
// (yuv420p, even dimensions, +faststart) that browsers play:
//   ffmpeg -y -framerate FPS -start_number A -i DIR/STEM_%04d.png -frames:v N
//          -vf pad=ceil(iw/2)*2:ceil(ih/2)*2 -c:v libx264 -pix_fmt yuv420p -crf CRF -movflags +faststart OUT
// The mp4 is written under a temporary name and renamed into place.

#include <string>

namespace vslsph::render {

struct VideoOptions {
  std::string frames_dir;  ///< folder of the PNG frames
  std::string stem;        ///< "frame" or "preview": files STEM_NNNN.png
  int first_frame = 1, last_frame = 1;
  double fps = 25;
  int crf = 18;            ///< x264 constant rate factor (0-51, lower is better)
  std::string output;      ///< .mp4 path
  std::string ffmpeg = "ffmpeg";  ///< program name or path
};

/// The full path of `program` found on PATH (or itself if it contains '/' and
/// is executable); empty if not found.
std::string find_program(const std::string& program);

/// Runs ffmpeg; throws std::runtime_error if ffmpeg is missing (saying how to
/// install it), a frame is missing, or ffmpeg fails (with the end of its log).
void make_video(const VideoOptions& options);

}  // namespace vslsph::render
