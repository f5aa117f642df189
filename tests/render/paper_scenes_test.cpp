// The paper's scenes in scenes/: each loads and validates (as `vslsph check`
// does), runs VSLSPH (the DFSPH twin of the ruins aside), and gives a speed of
// sound of at least 10x its fastest flow, so density varies about 1 %:
// a dam break's front runs at 2 sqrt(g H) (Ritter's solution), an emitter's
// jet lands at sqrt(v^2 + 2 g dy). Their render settings (walls, camera) parse.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "render/render_settings.h"
#include "sim/scene.h"

namespace vslsph::render {
namespace {

double fastest_flow_m_s(const Scene& s) {
  const double g = std::abs(s.gravity[1]);
  double v = 0;
  for (const auto& f : s.fluid) v = std::max(v, 2 * std::sqrt(g * (f.box.max[1] - s.domain.min[1])));
  for (const auto& e : s.emitters) v = std::max(v, std::sqrt(e.speed_m_s * e.speed_m_s + 2 * g * (e.position[1] - s.domain.min[1])));
  return v;
}

TEST(PaperScenes, RunVslsphWithASpeedOfSoundForTheirFastestFlow) {
  const std::string dir = std::string(VSLSPH_SOURCE_DIR) + "/scenes/";
  int checked = 0;
  for (const char* name : {"dam_break_2d", "dam_break_3d", "dragon", "pouring_tank", "ruins", "ruins_200k",
                           "ruins_dfsph", "demo_dam_break"}) {
    const std::string file = dir + name + ".json";
    if (std::string(name) == "dragon" && !std::filesystem::exists(dir + "../assets/dragon/ChineseDragon-10kv.off")) {
      ADD_FAILURE() << "skipped " << name << ": run assets/dragon/fetch_dragon.sh";
      continue;
    }
    Scene s;
    ASSERT_NO_THROW(s = load_scene(file)) << file;
    const bool twin = std::string(name) == "ruins_dfsph";
    EXPECT_EQ(s.solver.method, twin ? "dfsph" : "vslsph") << file;
    if (!twin) {
      ASSERT_TRUE(s.solver.params.contains("speed_of_sound")) << file;
      const double c = s.solver.params["speed_of_sound"].get<double>();
      EXPECT_GE(c, 10 * fastest_flow_m_s(s)) << file << ": fastest flow " << fastest_flow_m_s(s) << " m/s";
      EXPECT_LE(c, 15 * fastest_flow_m_s(s)) << file << ": needlessly stiff (small steps)";
    }
    if (s.dimension == 3) {
      EXPECT_NO_THROW(parse_render_settings(s)) << file;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

}  // namespace
}  // namespace vslsph::render
