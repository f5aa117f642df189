// Loading each mesh format through assimp: vertex and triangle counts after
// welding, bounds, the scene transform, and clear errors for bad files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "mesh_test_util.h"
#include "sim/json_reader.h"
#include "sim/mesh/mesh_loader.h"
#include "sim/scene.h"

namespace vslsph {
namespace {

using test::temp_folder;
using test::write_text;

// A box [0, 2] x [0, 1] x [0, 0.5] in each text format.
const char* kObj =
    "# box\nv 0 0 0\nv 2 0 0\nv 0 1 0\nv 2 1 0\nv 0 0 0.5\nv 2 0 0.5\nv 0 1 0.5\nv 2 1 0.5\n"
    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
const char* kOff =
    "OFF\n8 6 0\n0 0 0\n2 0 0\n0 1 0\n2 1 0\n0 0 0.5\n2 0 0.5\n0 1 0.5\n2 1 0.5\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 6\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n2 0 0\n0 1 0\n2 1 0\n0 0 0.5\n2 0 0.5\n0 1 0.5\n2 1 0.5\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

TriMesh reference_box() { return test::box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 0.5)); }

std::string stl_text(const TriMesh& m) {
  std::ostringstream s;
  s << "solid box\n";
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const Vec3 n = triangle_normal(m, t);
    s << "facet normal " << n[0] << " " << n[1] << " " << n[2] << "\nouter loop\n";
    for (Index k : m.triangles[t]) s << "vertex " << m.vertices[k][0] << " " << m.vertices[k][1] << " " << m.vertices[k][2] << "\n";
    s << "endloop\nendfacet\n";
  }
  s << "endsolid box\n";
  return s.str();
}

// glTF 2.0 with an embedded base64 buffer: 8 float3 positions + 36 uint16 indices,
// and a node translation of (1, 0, 0) that the loader must apply.
std::string gltf_text(const TriMesh& m) {
  std::string bytes;
  for (const Vec3& v : m.vertices)
    for (int d = 0; d < 3; ++d) {
      const float f = float(v[d]);
      bytes.append(reinterpret_cast<const char*>(&f), 4);
    }
  for (const auto& t : m.triangles)
    for (Index k : t) {
      const std::uint16_t i = std::uint16_t(k);
      bytes.append(reinterpret_cast<const char*>(&i), 2);
    }
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string enc;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 2]));
    enc += b64[(v >> 18) & 63];
    enc += b64[(v >> 12) & 63];
    enc += i + 1 < bytes.size() ? b64[(v >> 6) & 63] : '=';
    enc += i + 2 < bytes.size() ? b64[v & 63] : '=';
  }
  const std::size_t pos_bytes = m.vertex_count() * 12, idx_bytes = m.triangle_count() * 6;
  std::ostringstream s;
  s << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": [1, 0, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": )" << bytes.size() << R"(, "uri": "data:application/octet-stream;base64,)" << enc << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" << pos_bytes << R"(},
                  {"buffer": 0, "byteOffset": )" << pos_bytes << R"(, "byteLength": )" << idx_bytes << R"(}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" << m.vertex_count()
    << R"(, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0.5]},
                {"bufferView": 1, "componentType": 5123, "count": )" << 3 * m.triangle_count() << R"(, "type": "SCALAR"}]})";
  return s.str();
}

void expect_box(const TriMesh& m, const Vec3& lo, const Vec3& hi, const std::string& what) {
  EXPECT_EQ(m.vertex_count(), 8u) << what;
  EXPECT_EQ(m.triangle_count(), 12u) << what;
  EXPECT_TRUE(m.lower().isApprox(lo, 1e-6)) << what << ": lower " << m.lower().transpose();
  EXPECT_TRUE(m.upper().isApprox(hi, 1e-6)) << what << ": upper " << m.upper().transpose();
  EXPECT_NEAR(m.area(), 2 * (2 * 1 + 2 * 0.5 + 1 * 0.5), 1e-5) << what;
  EXPECT_NEAR(m.signed_volume(), 1.0, 1e-5) << what << " (winding must face outwards)";
}

TEST(MeshLoader, EachTextFormatGivesTheBox) {
  const auto dir = temp_folder();
  write_text(dir / "box.obj", kObj);
  write_text(dir / "box.off", kOff);
  write_text(dir / "box.ply", kPly);
  write_text(dir / "box.stl", stl_text(reference_box()));
  for (const char* name : {"box.obj", "box.off", "box.ply", "box.stl"})
    expect_box(load_mesh((dir / name).string(), "s.json", "f"), Vec3(0, 0, 0), Vec3(2, 1, 0.5), name);
}

TEST(MeshLoader, GltfNodeTransformIsApplied) {
  const auto dir = temp_folder();
  write_text(dir / "box.gltf", gltf_text(reference_box()));
  expect_box(load_mesh((dir / "box.gltf").string(), "s.json", "f"), Vec3(1, 0, 0), Vec3(3, 1, 0.5), "box.gltf");
}

TEST(MeshLoader, BinaryFormatsWrittenByAssimpReadBack) {
  const auto dir = temp_folder();
  for (const auto& [format, name] : std::vector<std::pair<std::string, std::string>>{
           {"fbxa", "box.fbx"}, {"glb2", "box.glb"}, {"stlb", "box_b.stl"}, {"plyb", "box_b.ply"}, {"collada", "box.dae"}}) {
    export_mesh(reference_box(), (dir / name).string(), format);
    TriMesh m = load_mesh((dir / name).string(), "s.json", "f");
    // FBX is written in centimetres by some tools; assimp's exporter keeps units, check the shape.
    expect_box(m, Vec3(0, 0, 0), Vec3(2, 1, 0.5), name);
  }
}

TEST(MeshLoader, SceneTransformScalesRotatesTranslates) {
  const auto dir = temp_folder();
  write_text(dir / "box.obj", kObj);
  write_text(dir / "scene.json", R"({
    "dimension": 3, "particle_radius": 0.05,
    "domain": {"min": [-5, -5, -5], "max": [5, 5, 5]},
    "fluid": [{"box": {"min": [-4, -4, -4], "max": [-3, -3, -3]}}],
    "obstacles": [{"mesh": "box.obj", "scale": 2, "rotation": [0, 90, 0], "translation": [1, 0, 0]},
                  {"mesh": "box.obj", "rotation": {"axis": [0, 0, 1], "angle": 90}, "mode": "container"}],
    "time": {"end": 0.1}})");
  const Scene s = load_scene((dir / "scene.json").string());
  ASSERT_EQ(s.obstacles.size(), 2u);
  // Scale 2: [0,4]x[0,2]x[0,1]; 90 deg about Y maps (x, z) -> (z, -x): x in [0,1], z in [-4,0]; then +1 in x.
  const TriMesh& a = *s.obstacles[0].mesh.mesh;
  EXPECT_TRUE(a.lower().isApprox(Vec3(1, 0, -4), 1e-9)) << a.lower().transpose();
  EXPECT_TRUE(a.upper().isApprox(Vec3(2, 2, 0), 1e-9)) << a.upper().transpose();
  EXPECT_NEAR(a.signed_volume(), 8, 1e-9);
  // 90 deg about Z maps (x, y) -> (-y, x).
  const TriMesh& b = *s.obstacles[1].mesh.mesh;
  EXPECT_TRUE(b.lower().isApprox(Vec3(-1, 0, 0), 1e-9)) << b.lower().transpose();
  EXPECT_TRUE(b.upper().isApprox(Vec3(0, 2, 0.5), 1e-9)) << b.upper().transpose();
  EXPECT_EQ(s.obstacles[1].mode, ObstacleMode::kContainer);
}

// A scene naming `mesh` as obstacles[0]; returns the InputError (or "" if none).
std::string scene_error(const std::filesystem::path& dir, const std::string& mesh, std::string* field = nullptr) {
  write_text(dir / "scene.json", R"({
    "dimension": 3, "particle_radius": 0.05,
    "domain": {"min": [-5, -5, -5], "max": [5, 5, 5]},
    "fluid": [{"box": {"min": [-4, -4, -4], "max": [-3, -3, -3]}}],
    "obstacles": [{"mesh": ")" + mesh + R"("}],
    "time": {"end": 0.1}})");
  try {
    load_scene((dir / "scene.json").string());
  } catch (const InputError& e) {
    if (field) *field = e.field();
    return e.what();
  }
  return "";
}

TEST(MeshLoader, BadFilesGiveClearErrorsNamingFileAndField) {
  const auto dir = temp_folder();
  write_text(dir / "empty.obj", "");
  write_text(dir / "corrupt.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                  "property float y\nproperty float z\nelement face 50\n"
                                  "property list uchar int vertex_indices\nend_header\n\x01\x02\x03");
  write_text(dir / "corrupt.stl", std::string("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n", 46));
  write_text(dir / "notes.txt", "these are not the meshes you are looking for\n");
  write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");  // vertices, no faces
  std::filesystem::create_directories(dir / "folder.obj");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing.obj", "does not exist"}, {"empty.obj", "is empty"},        {"corrupt.ply", "corrupt"},
      {"corrupt.stl", ""},               {"notes.txt", "cannot read"},     {"points.obj", ""},
      {"folder.obj", "is a directory"}};
  for (const auto& [name, expected] : cases) {
    std::string field;
    std::fprintf(stderr, "bad mesh file case: %s\n", name.c_str());
    const std::string message = scene_error(dir, name, &field);
    ASSERT_FALSE(message.empty()) << name << " was accepted";
    EXPECT_EQ(field, "obstacles[0].mesh") << name << ": " << message;
    EXPECT_NE(message.find((dir / name).lexically_normal().string()), std::string::npos) << message;
    EXPECT_NE(message.find("scene.json"), std::string::npos) << message;
    if (!expected.empty()) {
      EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
  }
}

TEST(MeshLoader, CliCheckExitsWithCode2ForAMissingMesh) {
  const auto dir = temp_folder();
  scene_error(dir, "missing.obj");
  const std::string cmd = std::string(VSLSPH_BINARY) + " check " + (dir / "scene.json").string() + " > " +
                          (dir / "out.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(dir / "out.txt");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("missing.obj"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("obstacles[0].mesh"), std::string::npos) << text.str();
}

TEST(MeshLoader, TwoDimensionalScenesRejectObstacles) {
  const auto dir = temp_folder();
  write_text(dir / "box.obj", kObj);
  write_text(dir / "scene.json", R"({"dimension": 2, "particle_radius": 0.05,
    "domain": {"min": [-5, -5], "max": [5, 5]}, "fluid": [{"box": {"min": [-4, -4], "max": [-3, -3]}}],
    "obstacles": [{"mesh": "box.obj"}], "time": {"end": 0.1}})");
  try {
    load_scene((dir / "scene.json").string());
    FAIL() << "a 2D scene accepted a mesh obstacle";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "obstacles");
    EXPECT_NE(std::string(e.what()).find("3D"), std::string::npos) << e.what();
  }
}

// A long, thin scale keeps the area small (the first limit passes) while the
// edges run 2e12 m, which the boundary sampler walks in steps of s / 6: on the
// tank so scaled `vslsph check` set out on about 1e14 steps and was stopped
// after 90 s (issue 16, found beside the UBSan run of SceneCorpus).
TEST(MeshLoader, LongThinScaleIsRefusedBeforeTheSamplerWalksItsEdges) {
  const auto dir = temp_folder();
  write_text(dir / "box.obj", kObj);
  const std::string head = R"({"dimension": 3, "particle_radius": 0.05,
    "domain": {"min": [-5, -5, -5], "max": [5, 5, 5]}, "fluid": [{"box": {"min": [-4, -4, -4], "max": [-3, -3, -3]}}],
    "time": {"end": 0.1}, "obstacles": [{"mesh": "box.obj", "scale": )";
  write_text(dir / "plain.json", head + "[1, 1, 1]}]}");
  EXPECT_NO_THROW(load_scene((dir / "plain.json").string()));
  write_text(dir / "thin.json", head + "[1e12, 1e-12, 1e-12]}]}");
  try {
    load_scene((dir / "thin.json").string());
    FAIL() << "a 2e12 m long, 1e-12 m thin obstacle was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "obstacles[0]");
    EXPECT_NE(std::string(e.what()).find("edges longer than two particle spacings"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("is its scale right?"), std::string::npos) << e.what();
  }
}

TEST(MeshLoader, UnknownObstacleKeyIsRejected) {
  const auto dir = temp_folder();
  write_text(dir / "box.obj", kObj);
  write_text(dir / "scene.json", R"({"dimension": 3, "particle_radius": 0.05,
    "domain": {"min": [-5, -5, -5], "max": [5, 5, 5]}, "fluid": [{"box": {"min": [-4, -4, -4], "max": [-3, -3, -3]}}],
    "obstacles": [{"mesh": "box.obj", "scael": 2}], "time": {"end": 0.1}})");
  try {
    load_scene((dir / "scene.json").string());
    FAIL() << "a misspelt key was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "obstacles[0].scael");
  }
}

}  // namespace
}  // namespace vslsph
