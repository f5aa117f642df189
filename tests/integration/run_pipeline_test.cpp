// End to end through the CLI: `vslsph run` on tiny scenes produces frame PNGs
// and an mp4 that ffprobe reports with the expected frame count, size and
// codec (H.264, yuv420p). 2D: simulate -> preview -> video; 3D: simulate ->
// surface -> render -> video.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <unistd.h>
#include "tests/temp_dir.h"

namespace {

namespace fs = std::filesystem;

std::string capture(const std::string& command, int* status) {
  std::string out;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  *status = ::pclose(pipe);
  return out;
}

/// Width and height from a PNG's IHDR chunk.
bool png_size(const std::string& path, int* w, int* h) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24];
  if (!in.read(reinterpret_cast<char*>(b), 24)) return false;
  if (b[1] != 'P' || b[2] != 'N' || b[3] != 'G') return false;
  *w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
  *h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
  return true;
}

struct Probe {
  std::string codec, pix_fmt;
  int width = 0, height = 0, frames = 0;
};

Probe ffprobe(const std::string& mp4) {
  int status = 0;
  const std::string out = capture("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                                  "stream=codec_name,pix_fmt,width,height,nb_read_frames -of default=noprint_wrappers=1 '" +
                                      mp4 + "'",
                                  &status);
  Probe p;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "codec_name") p.codec = v;
    if (k == "pix_fmt") p.pix_fmt = v;
    if (k == "width") p.width = std::atoi(v.c_str());
    if (k == "height") p.height = std::atoi(v.c_str());
    if (k == "nb_read_frames") p.frames = std::atoi(v.c_str());
  }
  return p;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = vslsph::test::temp_path(name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(RunPipeline, TwoDimensionalSceneGivesPreviewsAndAVideo) {
  if (std::system("ffprobe -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffprobe not installed";
  const fs::path dir = fresh_dir("run2d");
  const fs::path scene = dir / "run_tiny_2d.json";
  // 0.2 s at 25 fps: 5 frames; the preview is 162 px wide, its height from the domain (made even).
  std::ofstream(scene) << R"({
    "name": "run_tiny_2d", "dimension": 2, "particle_radius": 0.01,
    "gravity": [0, -9.81], "domain": {"min": [0, 0], "max": [0.6, 0.3]},
    "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
    "time": {"end": 0.2, "fps": 25, "dt_max": 0.002}, "solver": {"method": "wcsph"},
    "preview": {"width": 162, "color": "speed"}
  })";
  int status = 0;
  const std::string log = capture(std::string(VSLSPH_BINARY) + " run '" + scene.string() + "' --out '" +
                                      (dir / "out").string() + "'",
                                  &status);
  ASSERT_EQ(status, 0) << log;
  for (int f = 1; f <= 5; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "preview/preview_%04d.png", f);
    int w = 0, h = 0;
    ASSERT_TRUE(png_size((dir / "out" / name).string(), &w, &h)) << name << "\n" << log;
    EXPECT_EQ(w, 162);
    EXPECT_EQ(h % 2, 0);
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "preview" / "preview_0006.png"));
  const Probe p = ffprobe((dir / "out" / "run_tiny_2d_preview.mp4").string());
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.pix_fmt, "yuv420p");
  EXPECT_EQ(p.frames, 5);
  int w = 0, h = 0;
  png_size((dir / "out" / "preview" / "preview_0001.png").string(), &w, &h);
  EXPECT_EQ(p.width, w);
  EXPECT_EQ(p.height, h);
  // A second run finds every stage complete and leaves the frames alone.
  const auto before = fs::last_write_time(dir / "out" / "preview" / "preview_0003.png");
  const std::string again = capture(std::string(VSLSPH_BINARY) + " run '" + scene.string() + "' --out '" +
                                        (dir / "out").string() + "' --no-video",
                                    &status);
  ASSERT_EQ(status, 0) << again;
  EXPECT_EQ(fs::last_write_time(dir / "out" / "preview" / "preview_0003.png"), before);
  fs::remove_all(dir);
}

TEST(RunPipeline, ThreeDimensionalSceneIsSurfacedRenderedAndEncoded) {
  if (std::system("ffprobe -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffprobe not installed";
  const fs::path dir = fresh_dir("run3d");
  const fs::path scene = dir / "run_tiny_3d.json";
  // 0.08 s at 25 fps: 2 frames of 216 particles, rendered at 66x50 with 2 spp.
  std::ofstream(scene) << R"({
    "name": "run_tiny_3d", "dimension": 3, "particle_radius": 0.01,
    "gravity": [0, -9.81, 0], "domain": {"min": [0, 0, 0], "max": [0.3, 0.2, 0.2]},
    "fluid": [{"box": {"min": [0, 0, 0], "max": [0.12, 0.12, 0.12]}}],
    "time": {"end": 0.08, "fps": 25, "dt_max": 0.002}, "solver": {"method": "wcsph"},
    "render": {"width": 66, "height": 50, "spp": 2}
  })";
  int status = 0;
  const std::string log = capture(std::string(VSLSPH_BINARY) + " run '" + scene.string() + "' --out '" +
                                      (dir / "out").string() + "'",
                                  &status);
  ASSERT_EQ(status, 0) << log;
  for (int f = 1; f <= 2; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/frame_%04d.png", f);
    int w = 0, h = 0;
    ASSERT_TRUE(png_size((dir / "out" / name).string(), &w, &h)) << name << "\n" << log;
    EXPECT_EQ(w, 66);
    EXPECT_EQ(h, 50);
  }
  // The log is a pipe, not a terminal: one line per rendered frame, no within-frame progress lines.
  int render_lines = 0, frame_lines[3] = {0, 0, 0};
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("[render]", 0) != 0) continue;
    ++render_lines;
    for (int f = 1; f <= 2; ++f)
      if (line.rfind("[render] frame " + std::to_string(f) + " ->", 0) == 0) ++frame_lines[f];
  }
  EXPECT_EQ(render_lines, 2) << log;
  EXPECT_EQ(frame_lines[1], 1) << log;
  EXPECT_EQ(frame_lines[2], 1) << log;
  const Probe p = ffprobe((dir / "out" / "run_tiny_3d.mp4").string());
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.frames, 2);
  EXPECT_EQ(p.width, 66);
  EXPECT_EQ(p.height, 50);
  fs::remove_all(dir);
}

}  // namespace
