#include "surface/surface_params.h"

#include "sim/json_reader.h"

namespace vslsph {

// (6 / pi)^(1/3): the sphere with the volume (2 pscale)^3 of the particle's lattice cell.
double default_radius_scale() { return 1.2407009817988; }

double default_droplet_radii() { return 1.0; }

std::vector<FilterStep> default_filters(double r) {
  FilterStep dilate;
  dilate.kind = FilterStep::Kind::kDilate;
  dilate.distance_m = 1.0 * r;
  FilterStep smooth;
  smooth.kind = FilterStep::Kind::kMeanCurvature;
  smooth.iterations = 2;
  FilterStep erode = dilate;
  erode.kind = FilterStep::Kind::kErode;
  return {dilate, smooth, erode};
}

namespace {

FilterStep parse_filter(JsonObject& o, double particle_radius_m) {
  if (!o.has("op")) o.fail("op", "missing (expected dilate, erode, gaussian, mean, median, mean_curvature "
                                 "or laplacian)");
  const std::string op = o.choice(
      "op", "", {"dilate", "erode", "gaussian", "mean", "median", "mean_curvature", "laplacian"});
  FilterStep s;
  s.iterations = int(o.integer("iterations", 1, 1, 100));
  if (op == "dilate" || op == "erode") {
    s.kind = op == "dilate" ? FilterStep::Kind::kDilate : FilterStep::Kind::kErode;
    if (!o.has("radii")) o.fail("radii", "missing (expected the offset in particle radii, a number > 0)");
    s.distance_m = o.positive("radii", 1) * particle_radius_m;
  } else if (op == "gaussian" || op == "mean" || op == "median") {
    s.kind = op == "gaussian" ? FilterStep::Kind::kGaussian
             : op == "mean"   ? FilterStep::Kind::kMean
                              : FilterStep::Kind::kMedian;
    s.width_voxels = int(o.integer("width", 1, 1, 8));
  } else {
    s.kind = op == "mean_curvature" ? FilterStep::Kind::kMeanCurvature : FilterStep::Kind::kLaplacian;
  }
  o.finish();
  return s;
}

}  // namespace

SurfaceParams parse_surface_params(const Scene& scene) {
  SurfaceParams p;
  const double r = scene.particle_radius;
  p.level_set.voxel_size_m = 0.5 * r;
  p.level_set.radius_scale = default_radius_scale();
  // Each method's own defaults: the spheres need the closing filters; the
  // colour field is smooth already ("filters" may add some) and needs droplets.
  auto method_defaults = [&p, r] {
    const bool density = p.method == "density";
    p.level_set.method = density ? LevelSetParams::Method::kDensity : LevelSetParams::Method::kSpheres;
    p.level_set.filters = density ? std::vector<FilterStep>{} : default_filters(r);
    p.level_set.droplet_radius_m = density ? default_droplet_radii() * r : 0.0;
    p.level_set.spray = density ? LevelSetParams::Spray::kPoints : LevelSetParams::Spray::kBalls;
    p.level_set.blur_iterations = density ? 1 : 0;
    p.level_set.blur_radius_m = r;
  };
  method_defaults();
  p.into_solids_m = r;
  if (!scene.json.is_object() || !scene.json.contains("surface")) return p;

  JsonObject s(scene.json.at("surface"), "surface", scene.file);
  p.method = s.choice("method", p.method, {"density", "spheres"});
  method_defaults();
  p.level_set.droplet_radius_m = s.positive("droplet_radius", p.level_set.droplet_radius_m / r, true) * r;
  if (p.level_set.droplet_radius_m > 4 * r)
    s.fail("droplet_radius", "expected the droplet ball radius in particle radii, a number in [0, 4]");
  if (p.level_set.droplet_radius_m > 0 && p.method != "density")
    s.fail("droplet_radius", "only the \"density\" method has droplets (the spheres method draws every particle)");
  if (s.has("spray") && p.method != "density")
    s.fail("spray", "only the \"density\" method has spray (the spheres method draws every particle)");
  const std::string spray = s.choice("spray", "points", {"points", "balls"});
  p.level_set.spray = spray == "points" ? LevelSetParams::Spray::kPoints : LevelSetParams::Spray::kBalls;
  if (s.has("spray_neighbors") && p.level_set.spray != LevelSetParams::Spray::kPoints)
    s.fail("spray_neighbors", "only spray \"points\" has a neighbour bound");
  p.level_set.spray_max_neighbors = int(s.integer("spray_neighbors", p.level_set.spray_max_neighbors, 1, 1000));
  p.level_set.iso_fraction = s.number("iso", p.level_set.iso_fraction);
  if (!(p.level_set.iso_fraction > 0 && p.level_set.iso_fraction < 1))
    s.fail("iso", "expected the colour-field iso value, a number in (0, 1)");
  p.level_set.voxel_size_m = s.positive("voxel_size", p.level_set.voxel_size_m);
  p.level_set.radius_scale = s.positive("radius_scale", p.level_set.radius_scale);
  if (p.level_set.radius_scale > 10) s.fail("radius_scale", "expected a value in (0, 10] (sphere radius / pscale)");
  if (s.has("blur")) {
    if (p.method != "density") s.fail("blur", "only the \"density\" method has a blur (use filters)");
    JsonObject b = s.object("blur");
    p.level_set.blur_radius_m = b.positive("radii", p.level_set.blur_radius_m / r) * r;
    if (p.level_set.blur_radius_m > 4 * r) b.fail("radii", "expected the blur's half width in particle radii, in (0, 4]");
    p.level_set.blur_iterations = int(b.integer("iterations", p.level_set.blur_iterations, 0, 20));
    b.finish();
  }
  p.level_set.half_width_voxels = s.positive("half_width", p.level_set.half_width_voxels);
  if (p.level_set.half_width_voxels < 2 || p.level_set.half_width_voxels > 20)
    s.fail("half_width", "expected a narrow-band half width in [2, 20] voxels");
  p.level_set.min_radius_voxels = s.positive("min_radius", p.level_set.min_radius_voxels, true);
  if (p.level_set.min_radius_voxels > 10) s.fail("min_radius", "expected a value in [0, 10] voxels");
  p.level_set.velocity = s.boolean("velocity", p.level_set.velocity);
  p.level_set.velocity_voxels = int(s.integer("velocity_voxels", p.level_set.velocity_voxels, 1, 4));
  if (p.level_set.velocity_voxels == 3)
    s.fail("velocity_voxels", "expected the \"vel\" grid's voxel in surface voxels: 1, 2 or 4");
  if (s.has("filters")) {
    const nlohmann::json& raw = s.raw("filters");
    if (!raw.is_array()) s.fail("filters", "expected an array of filter objects, got " + json_type_name(raw));
    p.level_set.filters.clear();
    for (std::size_t i = 0; i < raw.size(); ++i) {
      JsonObject f(raw[i], s.field("filters") + "[" + std::to_string(i) + "]", scene.file);
      p.level_set.filters.push_back(parse_filter(f, r));
    }
  }
  p.into_solids_m = s.positive("into_solids", p.into_solids_m / r, true) * r;
  if (p.into_solids_m > 4 * r)
    s.fail("into_solids", "expected how far the liquid reaches into the solids in particle radii, a number in [0, 4]");
  p.mesh = s.boolean("mesh", p.mesh);
  p.mesh_adaptivity = s.number("mesh_adaptivity", p.mesh_adaptivity);
  if (p.mesh_adaptivity < 0 || p.mesh_adaptivity > 1) s.fail("mesh_adaptivity", "expected a number in [0, 1]");
  p.vdb.half_float = s.boolean("half_float", p.vdb.half_float);
  const std::string compression = s.choice("compression", "blosc", {"blosc", "zip", "none"});
  p.vdb.compression = compression == "blosc" ? VdbWriteOptions::Compression::kBlosc
                      : compression == "zip" ? VdbWriteOptions::Compression::kZip
                                             : VdbWriteOptions::Compression::kNone;
  s.finish();
  return p;
}

}  // namespace vslsph
