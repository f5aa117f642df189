#pragma once
// What `vslsph info FILE` prints: the grids of a VDB file (name, value type,
// class, voxel size, bounds, active voxel or point counts, attributes,
// metadata) or the elements of a PLY file (counts, properties, bounds).

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vslsph {

struct GridInfo {
  std::string name;
  std::string value_type;     ///< OpenVDB grid type, e.g. "Tree_float_5_4_3", "ptdataidx"
  std::string grid_class;     ///< "level set", "fog volume", "staggered", "unknown"
  std::array<double, 3> voxel_size_m{};
  bool empty = true;          ///< no active voxels
  std::array<int, 3> index_min{}, index_max{};        ///< active voxel bounds, index space
  std::array<double, 3> world_min{}, world_max{};     ///< the same in world space, m (voxel centres)
  std::uint64_t active_voxels = 0;
  std::uint64_t points = 0;   ///< VDB Points grids only
  std::vector<std::string> attributes;  ///< "name (type)", VDB Points only
  bool has_range = false;     ///< scalar grids: min/max of active values
  double min_value = 0, max_value = 0;
  std::vector<std::pair<std::string, std::string>> metadata;
};

struct PlyElementInfo {
  std::string name;
  std::uint64_t count = 0;
  std::vector<std::string> properties;  ///< "type name" or "list uchar int name"
};

struct FileInfo {
  std::string path;
  std::string format;         ///< "vdb" or "ply"
  std::uint64_t bytes = 0;
  // VDB
  std::string vdb_version;
  std::vector<std::pair<std::string, std::string>> file_metadata;
  std::vector<GridInfo> grids;
  // PLY
  std::string ply_format;     ///< "binary_little_endian", "ascii", ...
  std::vector<std::string> comments;
  std::vector<PlyElementInfo> elements;
  bool has_bounds = false;    ///< PLY vertex x, y, z bounds
  std::array<double, 3> bounds_min{}, bounds_max{};
};

/// Inspects a .vdb or .ply file (by extension). Throws std::runtime_error
/// naming the file for unknown extensions or unreadable files.
FileInfo inspect_file(const std::string& path);
FileInfo inspect_vdb(const std::string& path);
FileInfo inspect_ply(const std::string& path);

/// Human-readable report, one fact per line.
std::string format_file_info(const FileInfo& info);

}  // namespace vslsph
