// Scene loading: defaults, and each kind of malformed input gives an InputError
// naming the file and the field.
#include <gtest/gtest.h>

#include "sim/json_reader.h"
#include "sim/scene.h"
#include "sim/simulation.h"

namespace vslsph {
namespace {

const char* kValid = R"({
  "dimension": 2, "particle_radius": 0.01,
  "domain": {"min": [0, 0], "max": [1, 1]},
  "fluid": [{"box": {"min": [0, 0], "max": [0.2, 0.2]}}],
  "time": {"end": 0.1}
})";

// Parses kValid with `edit` applied to its JSON and returns the error's field ("" if none).
std::string error_field(const std::function<void(nlohmann::json&)>& edit, std::string* message = nullptr) {
  nlohmann::json j = nlohmann::json::parse(kValid);
  edit(j);
  try {
    Scene s = parse_scene(j.dump(), "scenes/x.json");
    summarize_scene(s);  // phase two checks solver and effect parameters
  } catch (const InputError& e) {
    if (message) *message = e.what();
    EXPECT_EQ(e.file(), "scenes/x.json");
    EXPECT_NE(std::string(e.what()).find("scenes/x.json"), std::string::npos) << e.what();
    return e.field();
  }
  return "";
}

TEST(Scene, ValidSceneHasDocumentedDefaults) {
  const Scene s = parse_scene(kValid, "scenes/x.json");
  EXPECT_EQ(s.name, "x");
  EXPECT_EQ(s.dimension, 2);
  EXPECT_DOUBLE_EQ(s.rest_density, 1000);
  EXPECT_DOUBLE_EQ(s.support(), 0.04);
  EXPECT_DOUBLE_EQ(s.gravity[1], -9.81);
  EXPECT_EQ(s.kernel, KernelKind::kCubicSpline);
  EXPECT_DOUBLE_EQ(s.time.fps, 25);
  EXPECT_DOUBLE_EQ(s.time.cfl, 0.4);
  EXPECT_EQ(s.solver.method, "wcsph");
  EXPECT_EQ(s.frame_count(), 3);  // 0.1 s at 25 fps: frames end at 0.04, 0.08, 0.1 (rounded up)
  EXPECT_EQ(summarize_scene(s).fluid_particles, 100u);
}

TEST(Scene, MissingFieldIsNamed) {
  EXPECT_EQ(error_field([](auto& j) { j.erase("particle_radius"); }), "particle_radius");
  EXPECT_EQ(error_field([](auto& j) { j["time"].erase("end"); }), "time.end");
  EXPECT_EQ(error_field([](auto& j) { j["fluid"][0]["box"].erase("max"); }), "fluid[0].box.max");
}

TEST(Scene, WrongTypeIsNamed) {
  std::string msg;
  EXPECT_EQ(error_field([](auto& j) { j["particle_radius"] = "small"; }, &msg), "particle_radius");
  EXPECT_NE(msg.find("expected a number, got a string"), std::string::npos) << msg;
  EXPECT_EQ(error_field([](auto& j) { j["domain"]["min"] = {0, 0, 0}; }, &msg), "domain.min");
  EXPECT_NE(msg.find("expected an array of 2 numbers"), std::string::npos) << msg;
  EXPECT_EQ(error_field([](auto& j) { j["fluid"] = 3; }), "fluid");
}

TEST(Scene, UnknownKeyIsRejected) {
  EXPECT_EQ(error_field([](auto& j) { j["particle_radus"] = 0.01; }), "particle_radus");
  EXPECT_EQ(error_field([](auto& j) { j["time"]["ned"] = 1; }), "time.ned");
  EXPECT_EQ(error_field([](auto& j) { j["solver"] = {{"method", "wcsph"}, {"stiffnes", 1e5}}; }),
            "solver.stiffnes");
  EXPECT_EQ(error_field([](auto& j) { j["effects"] = {{"viscosity", {{"nu", 1e-6}, {"mu", 1}}}}; }),
            "effects.viscosity.mu");
  EXPECT_EQ(error_field([](auto& j) { j["effects"] = {{"vorticty", nlohmann::json::object()}}; }),
            "effects.vorticty");
  EXPECT_EQ(error_field([](auto& j) { j["solver"] = {{"method", "sph9000"}}; }), "solver.method");
}

TEST(Scene, ImpossibleValuesAreRejected) {
  EXPECT_EQ(error_field([](auto& j) { j["particle_radius"] = -0.01; }), "particle_radius");
  EXPECT_EQ(error_field([](auto& j) { j["dimension"] = 4; }), "dimension");
  EXPECT_EQ(error_field([](auto& j) { j["fluid"] = nlohmann::json::array(); }), "fluid");
  EXPECT_EQ(error_field([](auto& j) { j["fluid"][0]["box"]["max"] = {1.5, 0.2}; }), "fluid[0].box");
  EXPECT_EQ(error_field([](auto& j) { j["fluid"][0]["box"]["max"] = {0.005, 0.2}; }), "fluid[0].box");
  EXPECT_EQ(error_field([](auto& j) { j["domain"]["max"] = {0, 1}; }), "domain.max");
  EXPECT_EQ(error_field([](auto& j) { j["time"]["cfl"] = 2; }), "time.cfl");
  EXPECT_EQ(error_field([](auto& j) { j["kernel"] = "gaussian"; }), "kernel");
  EXPECT_EQ(error_field([](auto& j) {
              j["solver"] = {{"method", "wcsph"}, {"stiffness", 1e5}, {"speed_of_sound", 20}};
            }),
            "solver.stiffness");
}

TEST(Scene, InvalidJsonNamesTheFile) {
  try {
    parse_scene("{\"dimension\": 2,,}", "broken.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "broken.json");
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
  EXPECT_THROW(load_scene("/nonexistent/scene.json"), InputError);
}

}  // namespace
}  // namespace vslsph
