// The second (and last) OpenVDB translation unit of surface/: reading any VDB
// file's grids for `vslsph info`. It includes only the core and point headers.
#include <openvdb/openvdb.h>
#include <openvdb/points/PointCount.h>
#include <openvdb/points/PointDataGrid.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "surface/file_info.h"

namespace vslsph {
namespace {

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

std::vector<std::pair<std::string, std::string>> metadata_of(const openvdb::MetaMap& meta) {
  std::vector<std::pair<std::string, std::string>> out;
  for (auto it = meta.beginMeta(); it != meta.endMeta(); ++it)
    out.emplace_back(it->first, it->second ? it->second->str() : "");
  return out;
}

template <typename GridT>
bool scalar_range(const openvdb::GridBase& base, GridInfo* info) {
  const GridT* grid = dynamic_cast<const GridT*>(&base);
  if (!grid || grid->activeVoxelCount() == 0) return false;
  bool first = true;
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    const double v = double(*it);
    if (first || v < info->min_value) info->min_value = v;
    if (first || v > info->max_value) info->max_value = v;
    first = false;
  }
  info->has_range = true;
  return true;
}

GridInfo describe(const openvdb::GridBase& grid) {
  GridInfo g;
  g.name = grid.getName();
  g.value_type = grid.type();
  g.grid_class = openvdb::GridBase::gridClassToString(grid.getGridClass());
  const openvdb::Vec3d vs = grid.voxelSize();
  g.voxel_size_m = {vs[0], vs[1], vs[2]};
  g.active_voxels = grid.activeVoxelCount();
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  g.empty = box.empty();
  if (!g.empty) {
    const openvdb::Vec3d lo = grid.indexToWorld(box.min()), hi = grid.indexToWorld(box.max());
    for (int d = 0; d < 3; ++d) {
      g.index_min[d] = box.min()[d];
      g.index_max[d] = box.max()[d];
      g.world_min[d] = std::min(lo[d], hi[d]);
      g.world_max[d] = std::max(lo[d], hi[d]);
    }
  }
  if (const auto* points = dynamic_cast<const openvdb::points::PointDataGrid*>(&grid)) {
    g.points = openvdb::points::pointCount(points->tree());
    if (auto leaf = points->tree().cbeginLeaf()) {
      const auto& desc = leaf->attributeSet().descriptor();
      for (const auto& [name, pos] : desc.map())
        g.attributes.push_back(name + " (" + desc.type(pos).first + ")");
    }
  } else if (!scalar_range<openvdb::FloatGrid>(grid, &g)) {
    scalar_range<openvdb::DoubleGrid>(grid, &g);
  }
  g.metadata = metadata_of(grid);
  return g;
}

}  // namespace

FileInfo inspect_vdb(const std::string& path) {
  init_openvdb();
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  FileInfo info;
  info.path = path;
  info.format = "vdb";
  info.bytes = std::filesystem::file_size(path);
  try {
    openvdb::io::File file(path);
    file.open();
    info.vdb_version = file.version();
    if (auto meta = file.getMetadata()) info.file_metadata = metadata_of(*meta);
    openvdb::GridPtrVecPtr grids = file.getGrids();
    file.close();
    for (const auto& grid : *grids) info.grids.push_back(describe(*grid));
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error(path + ": cannot read the VDB file: " + e.what());
  }
  return info;
}

}  // namespace vslsph
