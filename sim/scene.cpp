#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "sim/json_reader.h"

namespace vslsph {

namespace {
// Part of every scene's hash: change it whenever a default that changes simulated results changes (a solver's
// force form, a kernel, a speed of sound), so that checkpoints and finished study runs of the old defaults
// are refused instead of resumed under the new ones. 2026-12-16: grad-h force for VSLSPH. 2026-12-21: the
// look-ahead CFL step with a first-step bound and a growth limit.
constexpr const char* kDefaultsEpoch = "defaults:2026-12-21";

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

BoxDesc read_box(JsonObject obj, std::size_t dim) {
  BoxDesc box;
  box.min = obj.required_numbers("min", dim);
  box.max = obj.required_numbers("max", dim);
  for (std::size_t d = 0; d < dim; ++d)
    if (!(box.max[d] > box.min[d]))
      obj.fail("max", "expected max > min in every axis (axis " + std::to_string(d) + ": min " +
                          std::to_string(box.min[d]) + ", max " + std::to_string(box.max[d]) + ")");
  obj.finish();
  return box;
}

std::string fmt_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

bool box_inside(const BoxDesc& inner, const BoxDesc& outer) {
  for (std::size_t d = 0; d < inner.min.size(); ++d)
    if (inner.min[d] < outer.min[d] || inner.max[d] > outer.max[d]) return false;
  return true;
}

// Sections that later stages (surface, render, preview) parse and check themselves.
const char* const kStageSections[] = {"surface", "render", "preview", "output"};

// Deepest nesting of arrays and objects a scene may use. The JSON library
// serialises recursively (for the scene hash): a file nested 100000 deep
// would overflow the stack. Real scenes nest 4 deep.
constexpr int kMaxNesting = 64;

void check_nesting(const std::string& text, const std::string& file) {
  int depth = 0, line = 1;
  bool in_string = false, escape = false;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') {
      if (++depth > kMaxNesting)
        throw InputError(file, "", "not valid JSON: nested more than " + std::to_string(kMaxNesting) +
                                       " arrays or objects deep (line " + std::to_string(line) + ")");
    }
    if (c == ']' || c == '}') --depth;
  }
}

// Limits (issue 16): 32-bit particle ids, and state that fits in this
// machine's memory. Counts are estimated from the lattices before anything is
// built, so that `vslsph check` never allocates for an absurd scene.
constexpr double kMaxParticles = 2147483647.0;  // ids are 32-bit (int32 in the VDB point files)
constexpr double kMaxFrames = 1e7;

double lattice_nodes(const BoxDesc& box, Real spacing) {
  double n = 1;
  for (std::size_t d = 0; d < box.min.size(); ++d) n *= std::floor((box.max[d] - box.min[d]) / spacing + 1e-9);
  return n;
}

// Edges longer than two spacings, summed per triangle (a shared edge counts
// twice): an upper bound of the long sharp and open edges that the boundary
// sampler walks in steps of s / 6, keeping a sample about every 0.78 s (a short
// edge costs at most 13 steps and 4 samples). A long, thin
// mesh (a scale like [1e12, 1e-12, 1e-12]) has almost no area but edges of
// 6e11 m, which the area estimate below misses (`vslsph check` of the tank so
// scaled set out on about 1e14 steps).
double long_edge_length(const TriMesh& mesh, double spacing) {
  double length = 0;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const double l = double((mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]]).norm());
      if (!(l <= 2 * spacing)) length += l;  // a NaN length makes the sum NaN: refused
    }
  return length;
}

void check_limits(const Scene& scene) {
  const double s = scene.spacing(), dim = scene.dimension;
  const double frames = double(scene.time.end_s) * double(scene.time.fps);
  if (!(frames <= kMaxFrames))
    throw InputError(scene.file, "time.end",
                     fmt_number(frames) + " frames (end * fps); expected at most " + fmt_number(kMaxFrames));
  double fluid = 0;
  for (const FluidBlockDesc& block : scene.fluid) fluid += lattice_nodes(block.box, s);
  for (const EmitterDesc& e : scene.emitters) {
    // A nozzle lattice of (2r / s + 1)^(D-1) particles per layer, one layer per s / speed.
    const double across = e.shape == "rectangle" ? (e.size_m[0] / s + 1) * (e.size_m[1] / s + 1)
                                                 : std::pow(2 * e.radius_m / s + 1, dim - 1);
    const double until = std::min(double(e.stop_s), double(scene.time.end_s));
    const double layers = until > e.start_s ? (until - e.start_s) * e.speed_m_s / s + 1 : 0;
    const double emitted = across * layers;
    if (!(emitted <= kMaxParticles))
      throw InputError(scene.file, e.field,
                       "would emit about " + fmt_number(emitted) + " particles by time.end; expected at most " +
                           fmt_number(kMaxParticles) + " (32-bit particle ids)");
    fluid += emitted;
  }
  // Domain walls: the lattice nodes on the faces of the wall box.
  double walls = 0;
  if (scene.domain_walls) {
    double all = 1, inner = 1;
    for (std::size_t d = 0; d < scene.domain.min.size(); ++d) {
      const double n = std::round((scene.domain.max[d] - scene.domain.min[d] + 2 * scene.particle_radius) / s);
      all *= n + 1;
      inner *= std::max(0.0, n - 1);
    }
    walls = all - inner;
  }
  // Obstacle and container meshes: one boundary particle per s^2 of surface
  // (a scale gone wrong shows here, before the sampler allocates for it).
  for (const ObstacleDesc& o : scene.obstacles) {
    const double samples = double(o.mesh.mesh->area()) / (s * s);
    if (!(samples <= kMaxParticles))
      throw InputError(scene.file, o.mesh.field,
                       "the mesh's surface of " + fmt_number(double(o.mesh.mesh->area())) +
                           " m^2 would take about " + fmt_number(samples) +
                           " boundary particles at this radius; expected at most " + fmt_number(kMaxParticles) +
                           " (is its scale right? the mesh spans " + fmt_number(double((o.mesh.mesh->upper() -
                           o.mesh.mesh->lower()).norm())) + " m)");
    walls += samples;
  }
  // A boundary far larger than the fluid it holds is almost always a mesh in
  // the wrong units; sampling it would take minutes and gigabytes first.
  for (const ObstacleDesc& o : scene.obstacles) {
    const double samples = double(o.mesh.mesh->area()) / (s * s);
    const double budget = 50 * fluid + 1e6;
    if (samples > budget)
      throw InputError(scene.file, o.mesh.field,
                       "the mesh's surface of " + fmt_number(double(o.mesh.mesh->area())) + " m^2 would take about " +
                           fmt_number(samples) + " boundary particles, more than 50 times the scene's " +
                           fmt_number(fluid) + " fluid particles (plus 1e6); is its scale right? (it spans " +
                           fmt_number(double((o.mesh.mesh->upper() - o.mesh.mesh->lower()).norm())) + " m)");
  }
  for (const ObstacleDesc& o : scene.obstacles) {
    const double length = long_edge_length(*o.mesh.mesh, s);
    const double samples = length / s;
    const double budget = std::min(kMaxParticles, 50 * fluid + 1e6);
    if (!(samples <= budget))
      throw InputError(
          scene.file, o.mesh.field,
          "the mesh's edges longer than two particle spacings total " + fmt_number(length) +
              " m, which the boundary sampler would walk into about " + fmt_number(samples) +
              " boundary particles; expected at most " + fmt_number(budget) +
              " (50 times the fluid particles plus 1e6, at most 32-bit ids); is its scale right? (it spans " +
              fmt_number(double((o.mesh.mesh->upper() - o.mesh.mesh->lower()).norm())) + " m)");
  }
  if (!(fluid + walls <= kMaxParticles))
    throw InputError(scene.file, "particle_radius",
                     "the scene would hold about " + fmt_number(fluid) + " fluid and " + fmt_number(walls) +
                         " wall particles at this radius; expected at most " + fmt_number(kMaxParticles) +
                         " in all (32-bit particle ids)");
  // Particle state alone (no neighbour lists): a lower bound of what a run needs.
  const double state = fluid * ((5 * dim + 6) * 8 + 4) + walls * ((dim + 2) * 8 + 8);
  const double machine = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
  if (machine > 0 && state > machine)
    throw InputError(scene.file, "particle_radius",
                     "the scene's " + fmt_number(fluid + walls) + " particles need at least " +
                         fmt_number(state / 1e9) + " GB for their state, more than this machine's " +
                         fmt_number(machine / 1e9) + " GB");
}

}  // namespace

int Scene::frame_count() const { return std::max(1, int(std::ceil(time.end_s * time.fps - 1e-9))); }

Scene parse_scene(const std::string& text, const std::string& file) {
  Scene scene;
  scene.file = file;
  check_nesting(text, file);
  try {
    scene.json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400
    throw InputError(file, "", std::string("not valid JSON: ") + e.what());
  }
  if (!scene.json.is_object())
    throw InputError(file, "", "expected a JSON object at the top level, got " + json_type_name(scene.json));
  JsonObject root(scene.json, "", file);
  scene.hash = fnv1a_hex(scene.json.dump() + kDefaultsEpoch);
  scene.name = root.string("name", std::filesystem::path(file).stem().string());
  if (scene.name.empty() || scene.name.find('/') != std::string::npos)
    root.fail("name", "expected a non-empty name without '/' (it names the output folder)");

  scene.dimension = int(root.integer("dimension", 0, 2, 3));
  if (!root.has("dimension")) root.fail("dimension", "missing (expected 2 or 3)");
  const std::size_t dim = std::size_t(scene.dimension);

  scene.particle_radius = root.required_positive("particle_radius");
  scene.rest_density = root.positive("rest_density", 1000);
  scene.support_factor = root.positive("support_factor", 4);
  if (scene.support_factor < 2.5 || scene.support_factor > 8)
    root.fail("support_factor", "expected a value in [2.5, 8] (support radius / particle radius)");
  const std::string kernel = root.choice("kernel", "cubic_spline", {"cubic_spline", "wendland_c2"});
  parse_kernel_kind(kernel, &scene.kernel);
  std::vector<Real> g(dim, 0);
  g[1] = -9.81;
  scene.gravity = root.numbers("gravity", dim, g);

  JsonObject domain = root.object("domain");
  if (!root.has("domain")) root.fail("domain", "missing (expected {\"min\": [...], \"max\": [...]})");
  scene.domain_walls = domain.boolean("walls", true);
  {
    BoxDesc box;
    box.min = domain.required_numbers("min", dim);
    box.max = domain.required_numbers("max", dim);
    for (std::size_t d = 0; d < dim; ++d)
      if (!(box.max[d] > box.min[d])) domain.fail("max", "expected max > min in every axis");
    scene.domain = box;
  }
  domain.finish();

  const std::string scene_dir = std::filesystem::path(file).parent_path().string();
  // Mesh references fold their files' digests into the checkpoint guard.
  std::string mesh_keys;
  // A scene with emitters may start without fluid.
  for (JsonObject block : root.objects("fluid", !root.has("emitters"))) {
    FluidBlockDesc fluid;
    fluid.field = block.path();
    if (block.has("mesh")) {
      if (block.has("box")) block.fail("box", "give either \"box\" or \"mesh\", not both");
      if (dim != 3) block.fail("mesh", "fluid filled from a mesh needs a 3D scene (dimension 3)");
      auto ref = std::make_shared<MeshRef>(read_mesh_ref(block, scene_dir));
      const Vec3 lo = ref->mesh->lower(), hi = ref->mesh->upper();
      fluid.box.min = {lo[0], lo[1], lo[2]};
      fluid.box.max = {hi[0], hi[1], hi[2]};
      mesh_keys += mesh_ref_key(*ref) + ";";
      fluid.mesh = std::move(ref);
    } else {
      if (!block.has("box"))
        block.fail("box", "missing (expected {\"min\": [...], \"max\": [...]}, or \"mesh\": a closed mesh file)");
      fluid.box = read_box(block.object("box"), dim);
    }
    fluid.velocity = block.numbers("velocity", dim, std::vector<Real>(dim, 0));
    block.finish();
    if (!box_inside(fluid.box, scene.domain))
      throw InputError(file, fluid.field + ".box", "lies (partly) outside the domain box");
    // A block thinner than one spacing holds no particle.
    for (std::size_t d = 0; d < dim; ++d)
      if (fluid.box.max[d] - fluid.box.min[d] < scene.spacing())
        throw InputError(file, fluid.field + ".box",
                         "thinner than one particle spacing (" + std::to_string(scene.spacing()) +
                             " m) in axis " + std::to_string(d) + ": it would hold no particle");
    scene.fluid.push_back(fluid);
  }

  const std::vector<JsonObject> obstacles = root.objects("obstacles", false);
  if (!obstacles.empty() && dim != 3)
    root.fail("obstacles", "mesh obstacles need a 3D scene (dimension 3); 2D scenes have only the domain walls");
  for (const JsonObject& o : obstacles) {
    scene.obstacles.push_back(read_obstacle(o, scene_dir));
    mesh_keys += mesh_ref_key(scene.obstacles.back().mesh) + ";";
  }
  if (!mesh_keys.empty()) scene.hash = fnv1a_hex(scene.hash + mesh_keys);
  for (const JsonObject& e : root.objects("emitters", false)) {
    EmitterDesc em = read_emitter(e, scene.dimension);
    for (std::size_t d = 0; d < dim; ++d)
      if (em.position[d] < scene.domain.min[d] || em.position[d] > scene.domain.max[d])
        throw InputError(file, em.field + ".position", "lies outside the domain box");
    scene.emitters.push_back(em);
  }

  JsonObject time = root.object("time");
  if (!root.has("time")) root.fail("time", "missing (expected at least {\"end\": seconds})");
  scene.time.end_s = time.required_positive("end");
  scene.time.fps = time.positive("fps", 25);
  scene.time.cfl = time.positive("cfl", 0.4);
  if (scene.time.cfl > 1) time.fail("cfl", "expected a CFL number in (0, 1]");
  scene.time.dt_min_s = time.positive("dt_min", 1e-6);
  scene.time.dt_max_s = time.positive("dt_max", 5e-3);
  if (scene.time.dt_max_s < scene.time.dt_min_s) time.fail("dt_max", "expected dt_max >= dt_min");
  scene.time.dt_first_s = time.positive("dt_first", 0, true);
  if (time.has("dt_first") && !(scene.time.dt_first_s >= scene.time.dt_min_s && scene.time.dt_first_s <= scene.time.dt_max_s))
    time.fail("dt_first", "expected a first step in [dt_min, dt_max] seconds");
  time.finish();

  if (root.has("solver")) {
    const nlohmann::json& solver = root.raw("solver");
    if (!solver.is_object()) root.fail("solver", "expected an object, got " + json_type_name(solver));
    scene.solver.params = solver;
    if (solver.contains("method")) {
      if (!solver["method"].is_string()) root.fail("solver.method", "expected a string");
      scene.solver.method = solver["method"].get<std::string>();
      scene.solver.params.erase("method");
    }
  }

  if (root.has("effects")) {
    JsonObject effects = root.object("effects");
    const nlohmann::json& raw = root.raw("effects");
    for (auto it = raw.begin(); it != raw.end(); ++it) {
      if (!it->is_object()) effects.fail(it.key(), "expected an object");
      scene.effects.push_back({it.key(), *it});
    }
  }

  scene.sort_interval = int(root.integer("sort_interval", 16, 0, 1000000));
  if (root.has("guard")) {
    JsonObject guard = root.object("guard");
    scene.guard.max_density_ratio = guard.positive("max_density_ratio", scene.guard.max_density_ratio);
    if (scene.guard.max_density_ratio <= 1)
      guard.fail("max_density_ratio", "expected a ratio rho / rho0 above 1");
    scene.guard.max_neighbors = guard.integer("max_neighbors", 0, 1, 1000000);
    guard.finish();
  }
  if (root.has("probes"))
    scene.probes = read_probes(root.object("probes"), scene.dimension, scene.domain.min, scene.domain.max);
  for (const char* section : kStageSections) root.raw(section);
  root.finish();
  check_limits(scene);
  return scene;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path);
}

}  // namespace vslsph
