// vslsph check SCENE: validate a scene and print its counts without simulating.
#include <fmt/format.h>

#include "apps/cli.h"
#include "sim/scene.h"
#include "sim/simulation.h"

namespace vslsph::cli {

Command add_check_command(CLI::App& app) {
  auto* sub = app.add_subcommand("check", "Validate a scene file and print its particle counts, domain and "
                                          "estimated memory, without simulating");
  auto scene_path = std::make_shared<std::string>();
  auto solver = std::make_shared<std::string>();
  sub->add_option("scene", *scene_path, "Scene file (JSON)")->required();
  sub->add_option("--solver", *solver, "Check under another solver method");
  return {sub, [=] {
            const Scene scene = load_scene(*scene_path);
            const SceneSummary s = summarize_scene(scene, *solver);
            fmt::print("scene: {} ({})\n", scene.name, scene.file);
            fmt::print("dimension: {}\n", scene.dimension);
            fmt::print("solver: {}\n", s.solver);
            std::string effects;
            for (const auto& e : s.effects) effects += (effects.empty() ? "" : ", ") + e;
            fmt::print("effects: {}\n", effects.empty() ? "none" : effects);
            fmt::print("fluid particles: {}\n", s.fluid_particles);
            fmt::print("boundary particles: {}\n", s.boundary_particles);
            std::string lo, hi;
            for (std::size_t d = 0; d < scene.domain.min.size(); ++d) {
              lo += fmt::format("{}{:g}", d ? ", " : "", scene.domain.min[d]);
              hi += fmt::format("{}{:g}", d ? ", " : "", scene.domain.max[d]);
            }
            fmt::print("domain: [{}] - [{}] m\n", lo, hi);
            fmt::print("particle radius: {:g} m, spacing {:g} m, support radius h0 {:g} m\n",
                       scene.particle_radius, s.spacing_m, s.support_m);
            fmt::print("time: {:g} s at {:g} fps = {} frames\n", scene.time.end_s, scene.time.fps, s.frames);
            fmt::print("estimated memory: {:.1f} MB of simulation heap (particles, neighbour lists, grids, solver "
                       "arrays: {:.0f} B per fluid particle; the program and its libraries come on top)\n",
                       s.memory_bytes / 1e6, s.fluid_particles > 0 ? s.memory_bytes / double(s.fluid_particles) : 0.0);
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
