#include "render/frame_files.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace vslsph::render {

bool file_exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

bool output_up_to_date(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  const auto out_time = std::filesystem::last_write_time(output, ec);
  if (ec) return false;
  for (const std::string& in : inputs) {
    const auto in_time = std::filesystem::last_write_time(in, ec);
    if (!ec && in_time > out_time) return false;
  }
  return true;
}

void resolve_frame_range(int frame_count, int* first, int* last) {
  if (*last < 0 || *last > frame_count) *last = frame_count;
  if (*first < 1) *first = 1;
  if (*first > *last)
    throw std::invalid_argument("--frames: the scene has frames 1-" + std::to_string(frame_count) +
                                ", the requested range is empty");
}

}  // namespace vslsph::render
