// Writes the seed corpora of the fuzz targets that read binary files, from
// the repository's meshes and fuzz_util.h's scene (scene seeds are scenes/
// itself): make_seeds DIR -> DIR/mesh, DIR/checkpoint, DIR/particle_vdb.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/fuzz_util.h"
#include "sim/io/particle_frame.h"
#include "sim/mesh/mesh_loader.h"
#include "sim/scene.h"
#include "sim/simulation.h"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* sub : {"mesh", "checkpoint", "particle_vdb", "corpus/scene", "corpus/mesh", "corpus/checkpoint",
                          "corpus/particle_vdb"})
    fs::create_directories(dir / sub);

  // Meshes: the first byte picks the extension (mesh_fuzzer.cpp: 0 obj, 1 stl, 2 ply, 3 off).
  const std::string src = VSLSPH_SOURCE_DIR;
  put(dir / "mesh/ruins.obj", std::string(1, '\0') + slurp(src + "/assets/ruins/ruins.obj"));
  const vslsph::TriMesh tank = vslsph::load_mesh(src + "/assets/tank/tank.obj", "seeds", "tank");
  for (const auto& [format, tag] : std::vector<std::pair<std::string, char>>{
           {"obj", 0}, {"stl", 1}, {"stlb", 1}, {"ply", 2}, {"plyb", 2}}) {
    const fs::path tmp = dir / ("tank." + format);
    vslsph::export_mesh(tank, tmp.string(), format);
    put(dir / ("mesh/tank_" + format), std::string(1, tag) + slurp(tmp));
    fs::remove(tmp);
    fs::remove(dir / "tank.mtl");  // the obj exporter's material file
  }
  put(dir / "mesh/box.off", std::string(1, '\3') +
                                "OFF\n8 6 0\n0 0 0\n2 0 0\n0 1 0\n2 1 0\n0 0 0.5\n2 0 0.5\n0 1 0.5\n2 1 0.5\n"
                                "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n");

  // Checkpoints of the fuzzed scene, at its start and after 0.04 s.
  const vslsph::Scene scene = vslsph::parse_scene(vslsph::fuzz::kCheckpointScene, "ckpt.json");
  vslsph::Simulation<2> sim(scene);
  for (int frame : {0, 1}) {
    if (frame == 1) {
      vslsph::FrameAccumulator acc;
      sim.advance_to(0.04, &acc);
    }
    std::ostringstream out;
    sim.save_checkpoint(out, frame);
    put(dir / ("checkpoint/state_" + std::to_string(frame) + ".bin"), out.str());
  }

  // A particle frame with every attribute, and one with P alone.
  vslsph::ParticleFrame frame;
  frame.time_s = 0.5;
  for (int i = 0; i < 24; ++i) {
    frame.position.push_back({0.01f * float(i % 4), 0.01f * float(i / 4 % 3), 0.01f * float(i / 12)});
    frame.velocity.push_back({0.1f, -0.2f * float(i), 0});
    frame.pscale.push_back(0.005f);
    frame.h.push_back(0.02f);
    frame.density.push_back(1000);
    frame.neighbors.push_back(i);
    frame.id.push_back(i);
  }
  vslsph::write_particle_frame_vdb((dir / "particle_vdb/full.vdb").string(), frame);
  vslsph::ParticleFrame bare;
  bare.position = frame.position;
  vslsph::write_particle_frame_vdb((dir / "particle_vdb/positions.vdb").string(), bare);
  std::printf("seeds written to %s\n", dir.c_str());
  return 0;
}
