#include "surface/file_info.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

namespace vslsph {

FileInfo inspect_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".vdb") return inspect_vdb(path);
  if (ext == ".ply") return inspect_ply(path);
  throw std::runtime_error(path + ": unknown file type \"" + ext + "\" (expected .vdb or .ply)");
}

namespace {

std::string triple(const std::array<double, 3>& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v[0], v[1], v[2]); }

}  // namespace

std::string format_file_info(const FileInfo& info) {
  std::string out = fmt::format("{}: {} file, {} bytes\n", info.path, info.format == "vdb" ? "VDB" : "PLY",
                                info.bytes);
  if (info.format == "vdb") {
    out += fmt::format("  file version: {}\n", info.vdb_version);
    for (const auto& [k, v] : info.file_metadata) out += fmt::format("  file metadata {}: {}\n", k, v);
    out += fmt::format("  grids: {}\n", info.grids.size());
    for (const GridInfo& g : info.grids) {
      out += fmt::format("  grid \"{}\"\n    type: {}\n    class: {}\n", g.name, g.value_type, g.grid_class);
      out += fmt::format("    voxel size: {} m\n", triple(g.voxel_size_m));
      if (g.points > 0 || !g.attributes.empty()) out += fmt::format("    points: {}\n", g.points);
      out += fmt::format("    active voxels: {}\n", g.active_voxels);
      if (g.empty) {
        out += "    bounds: empty\n";
      } else {
        out += fmt::format("    index bounds: [{}, {}, {}] - [{}, {}, {}]\n", g.index_min[0], g.index_min[1],
                           g.index_min[2], g.index_max[0], g.index_max[1], g.index_max[2]);
        out += fmt::format("    world bounds: {} - {} m (active voxel centres)\n", triple(g.world_min),
                           triple(g.world_max));
      }
      if (g.has_range) out += fmt::format("    value range: [{:.6g}, {:.6g}]\n", g.min_value, g.max_value);
      if (!g.attributes.empty()) {
        std::string list;
        for (const auto& a : g.attributes) list += (list.empty() ? "" : ", ") + a;
        out += fmt::format("    attributes: {}\n", list);
      }
      for (const auto& [k, v] : g.metadata) out += fmt::format("    metadata {}: {}\n", k, v);
    }
  } else {
    out += fmt::format("  format: {}\n", info.ply_format);
    for (const auto& c : info.comments) out += fmt::format("  comment: {}\n", c);
    for (const PlyElementInfo& e : info.elements) {
      std::string list;
      for (const auto& p : e.properties) list += (list.empty() ? "" : ", ") + p;
      out += fmt::format("  element {}: {} ({})\n", e.name, e.count, list);
    }
    if (info.has_bounds)
      out += fmt::format("  vertex bounds: {} - {}\n", triple(info.bounds_min), triple(info.bounds_max));
  }
  return out;
}

}  // namespace vslsph
