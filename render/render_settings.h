#pragma once
// The scene file's "render" section, parsed and checked (unknown keys are
// rejected, errors name the file and the field), with every default derived
// from the scene's domain when absent. docs/scene-format.md documents it.

#include <cstdint>
#include <string>
#include <vector>

#include "render/image.h"
#include "render/mesh.h"
#include "sim/scene.h"

namespace vslsph {
class JsonObject;
}

namespace vslsph::render {

enum class MaterialKind {
  kDiffuse,     ///< Lambertian reflectance `color` (or `texture` through the mesh's uv)
  kChecker,     ///< Lambertian, `color` and `color2` alternating in squares of `checker_size_m` (x-z plane)
  kDielectric,  ///< smooth dielectric: Fresnel reflection/refraction, Beer-Lambert absorption inside
  kThinGlass,   ///< a thin pane of index `ior`: Fresnel reflection off both faces, the rest passes
                ///< straight through tinted by `color` (transmittance per pass); casts no shadow
};

struct Material {
  MaterialKind kind = MaterialKind::kDiffuse;
  Rgb color = Rgb(0.8f, 0.8f, 0.8f);  ///< diffuse reflectance in [0, 1]
  Rgb color2 = Rgb(0.4f, 0.4f, 0.4f); ///< checker's second reflectance
  float checker_size_m = 0.1f;
  int texture = -1;                   ///< index into the renderer's textures; -1: none
  float ior = 1.33f;                  ///< index of refraction (water 1.33)
  Rgb absorption_per_m = Rgb::Zero(); ///< Beer-Lambert coefficient sigma_a, 1/m: T = exp(-sigma_a d)
};

/// A pinhole camera: vertical field of view, square pixels.
struct CameraDesc {
  Vec3f position = Vec3f(0, 1, 5);  ///< m
  Vec3f look_at = Vec3f::Zero();    ///< m
  Vec3f up = Vec3f(0, 1, 0);
  float fov_y_deg = 40;
};

/// A distant sun: irradiance on a surface facing it, with a small disk seen in
/// mirror reflections and refractions (diffuse surfaces get it as a delta light).
struct SunDesc {
  Vec3f direction = Vec3f(-0.4f, 1.0f, 0.6f).normalized();  ///< unit, from the scene towards the sun
  Rgb irradiance = Rgb(3.2f, 3.0f, 2.7f);                   ///< W/m^2 per channel; 0 switches the sun off
  float angular_radius_deg = 1.5f;                           ///< radius of the disk seen in reflections
};

/// A sky dome: radiance blended from `horizon` (elevation 0) to `zenith`;
/// below the horizon it is `ground` (seen only where there is no ground plane).
struct SkyDesc {
  Rgb zenith = Rgb(0.10f, 0.17f, 0.34f);
  Rgb horizon = Rgb(0.32f, 0.36f, 0.42f);
  Rgb ground = Rgb(0.12f, 0.11f, 0.10f);
};

struct GroundDesc {
  bool enabled = true;
  float height_m = 0;  ///< default: domain.min.y
  Material material;   ///< default: grey checker of domain extent / 16
};

/// The domain box's walls as drawn (the simulation's walls are always there,
/// render.walls only chooses how they look).
enum class WallStyle {
  kNone,     ///< not drawn
  kCutaway,  ///< solid walls (boxes of `thickness_m` outside the domain); the walls whose outer side faces
             ///< the camera are left out, so the camera looks into the box
  kGlass,    ///< all four side walls as thin glass panes; the floor solid
};

struct WallsDesc {
  WallStyle style = WallStyle::kNone;
  Vec3f lo = Vec3f::Zero(), hi = Vec3f::Zero();  ///< the domain box, m
  float thickness_m = 0.02f;  ///< solid walls and floor slab; default: 1.5 % of the domain's diagonal
  Material wall;   ///< solid walls: diffuse
  Material floor;  ///< the floor slab (inside the domain's footprint): checker
  Material glass;  ///< kThinGlass panes
};

/// How the scene's obstacle i ("obstacles"[i], sim/mesh/mesh_desc.h) looks:
/// render.obstacles[i] gives its colour or texture (default grey).
struct ObstacleLook {
  Material material;
  std::string texture_path;  ///< resolved against the scene file's folder; empty: `material.color`
  bool color_given = false;  ///< render.obstacles[i].color set: it overrides the mesh file's materials
  std::string field;         ///< "render.obstacles[0]", for messages
};

struct RenderSettings {
  int width = 1280, height = 720;  ///< pixels
  int spp = 16;                    ///< samples per pixel, stratified
  std::uint64_t seed = 1;          ///< same seed, same image
  int max_depth = 8;               ///< specular bounces
  float exposure = 1;              ///< factor on radiance before the tone curve
  ToneMap tone_map = ToneMap::kAces;
  CameraDesc camera;
  SunDesc sun;
  SkyDesc sky;
  Material water;  ///< the fluid surface: dielectric
  /// The spray points of the surface stage (surface/spray_points.h): diffuse
  /// white, each drawn as a sphere of its radius times `spray_radius_scale`.
  /// Half the particle's radius by default: a particle-sized ball reads as
  /// hail; spray is finer than the particles that carry it.
  Material spray;
  float spray_radius_scale = 0.5f;
  GroundDesc ground;
  WallsDesc walls;
  std::vector<ObstacleLook> obstacles;  ///< one per scene obstacle
};

/// Defaults for a scene: a camera framing fluid_reach_box (render/framing.h)
/// from the front, above; cut-away solid domain walls on a checker floor
/// slab; a plain ground under it; water with ior 1.33 and a blue-green tint.
RenderSettings default_render_settings(const Scene& scene);
/// default_render_settings overridden by the scene's "render" section.
/// Throws InputError naming the file and field, also for a camera that sees
/// none of fluid_reach_box. `width`, `height` > 0 override the section's
/// (command-line options) before the default camera is framed for them.
RenderSettings parse_render_settings(const Scene& scene, int width = 0, int height = 0);

/// Reads 3 numbers in [0, inf) as a colour (helpers shared with the preview section).
Rgb read_color(JsonObject& obj, const std::string& key, const Rgb& fallback);
Vec3f read_vec3(JsonObject& obj, const std::string& key, const Vec3f& fallback);
/// The folder of the scene file (for relative paths), with a trailing '/' or empty.
std::string scene_folder(const Scene& scene);

}  // namespace vslsph::render
