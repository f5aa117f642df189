// The only translation unit of sim/ that includes OpenVDB: particle frames as
// VDB Points (what Houdini's File SOP and OpenVDB tools read).
#include <openvdb/openvdb.h>
#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointCount.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <new>
#include <stdexcept>

#include "sim/io/atomic_file.h"
#include "sim/io/vdb_archive.h"
#include "sim/io/particle_frame.h"
#include "sim/io/vdb_size_check.h"

namespace vslsph {
namespace {

using openvdb::Vec3f;
namespace vp = openvdb::points;

void init_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

// Adapter over our storage for OpenVDB's point conversion (no copy).
template <typename T, typename Stored>
class Wrapper {
 public:
  using PosType = T;
  using value_type = T;
  explicit Wrapper(const std::vector<Stored>& data) : data_(data) {}
  std::size_t size() const { return data_.size(); }
  void getPos(std::size_t n, T& xyz) const { get(n, xyz); }
  void get(T& value, std::size_t n) const { get(n, value); }
  void get(T& value, std::size_t n, openvdb::Index) const { get(n, value); }

 private:
  void get(std::size_t n, T& out) const {
    if constexpr (std::is_same_v<Stored, std::array<float, 3>>) {
      out = T(data_[n][0], data_[n][1], data_[n][2]);
    } else {
      out = T(data_[n]);
    }
  }
  const std::vector<Stored>& data_;
};

template <typename T, typename Stored>
void add_attribute(vp::PointDataGrid& grid, const openvdb::tools::PointIndexGrid& index, const char* name,
                   const std::vector<Stored>& values) {
  if (values.empty()) return;
  vp::appendAttribute<T>(grid.tree(), name);
  Wrapper<T, Stored> wrapper(values);
  vp::populateAttribute<vp::PointDataTree, openvdb::tools::PointIndexTree, Wrapper<T, Stored>>(
      grid.tree(), index.tree(), name, wrapper);
}

}  // namespace

void write_particle_frame_vdb(const std::string& path, const ParticleFrame& frame) {
  init_openvdb();
  Wrapper<openvdb::Vec3R, std::array<float, 3>> positions(frame.position);
  // About 8 points per voxel: OpenVDB's own heuristic for point grids.
  float voxel = frame.size() > 8 ? vp::computeVoxelSize(positions, 8) : 1.0f;
  if (!(voxel > 0)) voxel = 1.0f;
  auto transform = openvdb::math::Transform::createLinearTransform(voxel);
  auto index = openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(positions, *transform);
  auto grid = vp::createPointDataGrid<vp::NullCodec, vp::PointDataGrid>(*index, positions, *transform);
  add_attribute<Vec3f>(*grid, *index, "v", frame.velocity);
  add_attribute<float>(*grid, *index, "pscale", frame.pscale);
  add_attribute<float>(*grid, *index, "h", frame.h);
  add_attribute<float>(*grid, *index, "density", frame.density);
  add_attribute<std::int32_t>(*grid, *index, "neighbors", frame.neighbors);
  add_attribute<std::int32_t>(*grid, *index, "id", frame.id);
  grid->setName("points");
  grid->insertMeta("time", openvdb::DoubleMetadata(frame.time_s));
  grid->insertMeta("dimension", openvdb::Int32Metadata(frame.dimension));

  try {
    write_file_atomically(path, [&](std::ostream& out) {
      write_vdb_archive(out, openvdb::GridCPtrVec{grid}, openvdb::MetaMap(), openvdb::io::Archive::DEFAULT_COMPRESSION_FLAGS);
    });
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error(path + ": cannot write the VDB file: " + e.what());
  }
}

ParticleFrame read_particle_frame_vdb(const std::string& path) {
  init_openvdb();
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such particle file");
  // OpenVDB allocates from the file's counts and sizes unchecked.
  check_vdb_sizes(path, [](const std::string& type) -> std::int64_t {
    if (type == openvdb::StringMetadata::staticTypeName() || !openvdb::Metadata::isRegisteredType(type)) return -1;
    return openvdb::Metadata::createMetadata(type)->size();
  });
  ParticleFrame frame;
  vp::PointDataGrid::Ptr grid;
  openvdb::GridBase::Ptr base;
  try {
    openvdb::io::File file(path);
    // No delayed loading (Debian's OpenVDB delays by default): every read of the file, the attribute
    // pages too, happens inside this try, where a corrupt size's bad_alloc or length_error is caught.
    file.open(/*delayLoad=*/false);
    // Only a VDB Points grid's tree is read: check_vdb_sizes walks those trees, not other grids'.
    for (auto it = file.beginName(); it != file.endName(); ++it) {
      if (!file.readGridMetadata(it.gridName())->isType<vp::PointDataGrid>()) continue;
      base = file.readGrid(it.gridName());
      break;
    }
    file.close();
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error(path + ": cannot read the VDB file: " + e.what());
  } catch (const std::bad_alloc&) {  // a size check_vdb_sizes lets through that this machine cannot hold
    throw std::runtime_error(path + ": corrupt VDB file: it asks for more memory than the machine has");
  } catch (const std::length_error&) {  // a corrupt count: OpenVDB sizes a std::vector from it (found by fuzzing)
    throw std::runtime_error(path + ": corrupt VDB file: it gives a count larger than any array can hold");
  }
  if (!base) throw std::runtime_error(path + ": holds no VDB Points grid");
  grid = openvdb::gridPtrCast<vp::PointDataGrid>(base);
  if (auto t = grid->getMetadata<openvdb::DoubleMetadata>("time")) frame.time_s = t->value();
  if (auto d = grid->getMetadata<openvdb::Int32Metadata>("dimension")) frame.dimension = d->value();

  // A corrupt tree can also fail here: a leaf without "P", or offsets that do not fit its arrays
  // (validateOffsets, before any index is read: AttributeHandle::get does not check).
  try {
    const auto leaf0 = grid->tree().cbeginLeaf();
    if (!leaf0) return frame;
    const vp::AttributeSet::Descriptor& desc = leaf0->attributeSet().descriptor();
    auto has = [&](const char* name) { return desc.find(name) != vp::AttributeSet::INVALID_POS; };
    const bool has_v = has("v"), has_pscale = has("pscale"), has_h = has("h"), has_density = has("density"),
               has_neighbors = has("neighbors"), has_id = has("id");
    for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf) {
      leaf->validateOffsets();
      // One element per point: with a variable stride a handle indexes up to the array's length
      // (validateOffsets' bound) in data that may be shorter.
      auto array = [&](const char* name) -> const vp::AttributeArray& {
        const vp::AttributeArray& a = leaf->constAttributeArray(name);
        if (!a.hasConstantStride())
          throw std::runtime_error(path + ": corrupt VDB file: attribute '" + name + "' has a variable stride");
        return a;
      };
      vp::AttributeHandle<Vec3f> p(array("P"));
      std::unique_ptr<vp::AttributeHandle<Vec3f>> v;
      std::unique_ptr<vp::AttributeHandle<float>> ps, h, rho;
      std::unique_ptr<vp::AttributeHandle<std::int32_t>> nb, id;
      if (has_v) v = std::make_unique<vp::AttributeHandle<Vec3f>>(array("v"));
      if (has_pscale) ps = std::make_unique<vp::AttributeHandle<float>>(array("pscale"));
      if (has_h) h = std::make_unique<vp::AttributeHandle<float>>(array("h"));
      if (has_density) rho = std::make_unique<vp::AttributeHandle<float>>(array("density"));
      if (has_neighbors) nb = std::make_unique<vp::AttributeHandle<std::int32_t>>(array("neighbors"));
      if (has_id) id = std::make_unique<vp::AttributeHandle<std::int32_t>>(array("id"));
      for (auto it = leaf->beginIndexOn(); it; ++it) {
        const openvdb::Vec3d world = grid->transform().indexToWorld(p.get(*it) + it.getCoord().asVec3d());
        frame.position.push_back({float(world.x()), float(world.y()), float(world.z())});
        if (v) {
          const Vec3f vel = v->get(*it);
          frame.velocity.push_back({vel.x(), vel.y(), vel.z()});
        }
        if (ps) frame.pscale.push_back(ps->get(*it));
        if (h) frame.h.push_back(h->get(*it));
        if (rho) frame.density.push_back(rho->get(*it));
        if (nb) frame.neighbors.push_back(nb->get(*it));
        if (id) frame.id.push_back(id->get(*it));
      }
    }
  } catch (const openvdb::Exception& e) {
    throw std::runtime_error(path + ": corrupt VDB file: " + e.what());
  }
  return frame;
}

void write_particle_frame_ply(const std::string& path, const ParticleFrame& frame, bool z_up) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment vslsph particles, metres, "
        << (z_up ? "Z up" : "Y up") << "\nelement vertex " << frame.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
           "property float vx\nproperty float vy\nproperty float vz\n"
           "property float pscale\nproperty float h\nproperty float density\nproperty int neighbors\n"
           "end_header\n";
    for (std::size_t i = 0; i < frame.size(); ++i) {
      std::array<float, 3> p = frame.position[i];
      std::array<float, 3> v = frame.velocity.empty() ? std::array<float, 3>{0, 0, 0} : frame.velocity[i];
      if (z_up) {  // (x, y, z) Y-up -> (x, -z, y) Z-up: a +90 degree rotation about X
        p = {p[0], -p[2], p[1]};
        v = {v[0], -v[2], v[1]};
      }
      float rest[3] = {frame.pscale.empty() ? 0.f : frame.pscale[i], frame.h.empty() ? 0.f : frame.h[i],
                       frame.density.empty() ? 0.f : frame.density[i]};
      const std::int32_t nb = frame.neighbors.empty() ? 0 : frame.neighbors[i];
      out.write(reinterpret_cast<const char*>(p.data()), 12);
      out.write(reinterpret_cast<const char*>(v.data()), 12);
      out.write(reinterpret_cast<const char*>(rest), 12);
      out.write(reinterpret_cast<const char*>(&nb), 4);
    }
  });
}

}  // namespace vslsph
