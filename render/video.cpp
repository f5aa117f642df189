#include "render/video.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sim/io/atomic_file.h"
#include "sim/run.h"

extern char** environ;

namespace vslsph::render {

namespace fs = std::filesystem;

std::string find_program(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

void make_video(const VideoOptions& o) {
  const std::string ffmpeg = find_program(o.ffmpeg);
  if (ffmpeg.empty())
    throw std::runtime_error("video: ffmpeg not found on PATH (install it, e.g. `apt-get install ffmpeg`)");
  for (int f = o.first_frame; f <= o.last_frame; ++f) {
    const std::string png = frame_path(o.frames_dir, o.stem, f, "png");
    if (!fs::exists(png)) throw std::runtime_error(png + ": missing frame for the video");
  }
  if (!(o.fps > 0)) throw std::runtime_error("video: expected a frame rate > 0");
  fs::create_directories(fs::path(o.output).parent_path().empty() ? fs::path(".") : fs::path(o.output).parent_path());
  const std::string temporary = temporary_path(o.output);
  const std::string log_path = o.output + ".ffmpeg.log";
  const std::vector<std::string> args = {
      ffmpeg, "-hide_banner", "-nostdin", "-y", "-framerate", std::to_string(o.fps), "-start_number",
      std::to_string(o.first_frame), "-i", (fs::path(o.frames_dir) / (o.stem + "_%04d.png")).string(), "-frames:v",
      std::to_string(o.last_frame - o.first_frame + 1), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
      "-pix_fmt", "yuv420p", "-crf", std::to_string(o.crf), "-movflags", "+faststart", "-f", "mp4", temporary};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) throw std::runtime_error("video: cannot start " + ffmpeg);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream log(log_path);
    std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    if (text.size() > 1500) text = "..." + text.substr(text.size() - 1500);
    std::error_code ec;
    fs::remove(temporary, ec);
    throw std::runtime_error("video: ffmpeg failed for " + o.output + " (log " + log_path + "):\n" + text);
  }
  commit_temporary(temporary, o.output);
  std::error_code ec;
  fs::remove(log_path, ec);
}

}  // namespace vslsph::render
