#include "render/ray_scene.h"

#include <cstring>
#include <limits>
#include <stdexcept>

namespace vslsph::render {

namespace {
void on_embree_error(void* user, RTCError code, const char* message) {
  auto* error = static_cast<std::string*>(user);
  if (error->empty()) *error = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
}
}  // namespace

RayScene::RayScene() : error_(std::make_unique<std::string>()) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("Embree: cannot create a device (error " +
                                         std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(device_, on_embree_error, error_.get());
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
}

RayScene::~RayScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

unsigned RayScene::add_mesh(TriangleMesh mesh, int material, bool water, bool glass) {
  if (mesh.normals.size() != mesh.vertices.size()) compute_vertex_normals(&mesh);
  auto g = std::make_unique<Geometry>(Geometry{std::move(mesh), material, water, {}});
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree owns these buffers (and pads them for its vector loads).
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), g->mesh.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), g->mesh.triangles.size()));
  if (!v || !idx) throw std::runtime_error(*error_ + " (geometry buffers)");
  for (std::size_t i = 0; i < g->mesh.vertices.size(); ++i) std::memcpy(v + 3 * i, g->mesh.vertices[i].data(), 12);
  for (std::size_t i = 0; i < g->mesh.triangles.size(); ++i) std::memcpy(idx + 3 * i, g->mesh.triangles[i].data(), 12);
  rtcSetGeometryMask(geom, water ? kMaskWater : glass ? kMaskGlass : kMaskOpaque);
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);  // the scene keeps its reference
  if (id != geometries_.size()) throw std::runtime_error("Embree: unexpected geometry id");
  geometries_.push_back(std::move(g));
  return id;
}

unsigned RayScene::add_spheres(const std::vector<Eigen::Vector4f>& spheres, int material) {
  auto g = std::make_unique<Geometry>(Geometry{TriangleMesh(), material, false, spheres});
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                        4 * sizeof(float), g->spheres.size()));
  if (!v) throw std::runtime_error(*error_ + " (sphere buffer)");
  for (std::size_t i = 0; i < g->spheres.size(); ++i) std::memcpy(v + 4 * i, g->spheres[i].data(), 16);
  rtcSetGeometryMask(geom, kMaskSpray);
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  if (id != geometries_.size()) throw std::runtime_error("Embree: unexpected geometry id");
  geometries_.push_back(std::move(g));
  return id;
}

void RayScene::commit() {
  rtcCommitScene(scene_);
  if (!error_->empty()) throw std::runtime_error(*error_);
}

bool RayScene::intersect(const Vec3f& o, const Vec3f& d, float t_near, float t_far, unsigned mask, Hit* hit) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = o.x(), rh.ray.org_y = o.y(), rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x(), rh.ray.dir_y = d.y(), rh.ray.dir_z = d.z();
  rh.ray.tnear = t_near;
  rh.ray.tfar = t_far;
  rh.ray.time = 0;
  rh.ray.mask = mask;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  const Geometry& g = *geometries_[rh.hit.geomID];
  hit->t = rh.ray.tfar;
  hit->position = o + rh.ray.tfar * d;
  hit->material = g.material;
  hit->water = g.water;
  if (!g.spheres.empty()) {
    const Eigen::Vector4f& s = g.spheres[rh.hit.primID];
    Vec3f n = hit->position - s.head<3>();
    const float len = n.norm();
    n = len > 0 ? Vec3f(n / len) : Vec3f(-d);
    hit->geometric_normal = hit->shading_normal = n;
    hit->uv.setZero();
    return true;
  }
  const auto& tri = g.mesh.triangles[rh.hit.primID];
  const float u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;
  // Our own winding convention (as compute_vertex_normals), not Embree's Ng sign.
  const Vec3f& p0 = g.mesh.vertices[tri[0]];
  hit->geometric_normal = (g.mesh.vertices[tri[1]] - p0).cross(g.mesh.vertices[tri[2]] - p0).normalized();
  Vec3f n = w * g.mesh.normals[tri[0]] + u * g.mesh.normals[tri[1]] + v * g.mesh.normals[tri[2]];
  const float len = n.norm();
  n = len > 0 ? Vec3f(n / len) : hit->geometric_normal;
  if (n.dot(hit->geometric_normal) < 0) n = -n;
  hit->shading_normal = n;
  if (g.mesh.uv.size() == g.mesh.vertices.size())
    hit->uv = w * g.mesh.uv[tri[0]] + u * g.mesh.uv[tri[1]] + v * g.mesh.uv[tri[2]];
  else
    hit->uv.setZero();
  return true;
}

bool RayScene::occluded(const Vec3f& o, const Vec3f& d, float t_near, float t_far, unsigned mask) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  ray.org_x = o.x(), ray.org_y = o.y(), ray.org_z = o.z();
  ray.dir_x = d.x(), ray.dir_y = d.y(), ray.dir_z = d.z();
  ray.tnear = t_near;
  ray.tfar = t_far;
  ray.time = 0;
  ray.mask = mask;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(scene_, &context, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
}

std::size_t RayScene::triangle_count() const {
  std::size_t n = 0;
  for (const auto& g : geometries_) n += g->mesh.triangles.size();
  return n;
}

std::size_t RayScene::sphere_count() const {
  std::size_t n = 0;
  for (const auto& g : geometries_) n += g->spheres.size();
  return n;
}

void RayScene::bounds(Vec3f* lo, Vec3f* hi) const {
  const float inf = std::numeric_limits<float>::infinity();
  *lo = Vec3f(inf, inf, inf);
  *hi = -*lo;
  for (const auto& g : geometries_)
  {
    for (const Vec3f& p : g->mesh.vertices) {
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    }
    for (const Eigen::Vector4f& s : g->spheres) {
      *lo = lo->cwiseMin(Vec3f(s.head<3>()));
      *hi = hi->cwiseMax(Vec3f(s.head<3>()));
    }
  }
}

}  // namespace vslsph::render
