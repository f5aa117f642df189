// Malformed scenes (issue 16): mutations of every real scene in scenes/ and
// scenes/tests/, every section including render, preview and output (wrong
// types, missing keys, NaN/Inf/huge numbers, negative sizes, empty arrays,
// deep nesting, non-UTF-8, absurd particle counts), each answered by
// parse_scene + summarize_scene (what `vslsph check` runs) and the stages'
// section parsers with an InputError naming the file and a field, or
// accepted, and never a crash.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "sim/json_reader.h"
#include "sim/scene.h"
#include "sim/simulation.h"
#include "render/output_settings.h"
#include "render/preview/preview_settings.h"
#include "render/render_settings.h"
#include "surface/surface_params.h"
#include "tests/reliability/memory_cap.h"
#include "tests/temp_dir.h"

namespace vslsph {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

struct Mutation {
  std::string label;
  std::string text;
  bool must_refuse = false;  ///< malformed whatever the field (else a valid variant may pass)
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Real scenes whose unmutated text loads (dragon's mesh is not in the repository).
std::vector<fs::path> real_scenes() {
  std::vector<fs::path> out;
  for (const char* dir : {"scenes", "scenes/tests", "scenes/bench"})
    for (const auto& e : fs::directory_iterator(fs::path(VSLSPH_SOURCE_DIR) / dir))
      if (e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The real scenes' render, preview and output sections are short; these are
// the tiny 3D and 2D dam breaks with every key of those sections given
// (docs/scene-format.md), so that each key's parser is mutated too.
std::vector<std::pair<fs::path, std::string>> full_stage_scenes() {
  const fs::path dir = fs::path(VSLSPH_SOURCE_DIR) / "scenes/tests";
  std::ifstream in3(dir / "dam_break_3d_tiny.json"), in2(dir / "dam_break_2d_tiny.json");
  json d3 = json::parse(in3), d2 = json::parse(in2);
  d3["render"] = json::parse(R"({"width": 320, "height": 180, "spp": 4, "seed": 3, "max_depth": 6, "exposure": 1.2,
    "tone_map": "reinhard", "camera": {"position": [0.6, 1.2, 2.5], "look_at": [0.6, 0.2, 0.2], "up": [0, 1, 0], "fov": 45},
    "sun": {"direction": [-0.4, 1, 0.6], "irradiance": [3.2, 3.0, 2.7], "angular_radius": 1.5},
    "sky": {"zenith": [0.1, 0.17, 0.34], "horizon": [0.32, 0.36, 0.42], "ground": [0.12, 0.11, 0.1]},
    "water": {"ior": 1.33, "absorption": [1.6, 0.45, 0.25]},
    "walls": {"style": "glass", "color": [0.55, 0.56, 0.58], "thickness": 0.02, "glass_tint": [0.92, 0.96, 0.94]},
    "ground": {"enabled": true, "height": -0.05, "color": [0.3, 0.29, 0.27], "color2": [0.6, 0.6, 0.6], "checker_size": 0.1}})");
  const json preview = json::parse(R"({"width": 320, "height": 180, "supersample": 2, "color": "speed",
    "color_map": "magma", "range": [0, 2], "background": [0.97, 0.97, 0.97], "legend": true, "radius_scale": 1.5,
    "walls": false})");
  d3["preview"] = preview;
  d3["preview"]["camera"] = d3["render"]["camera"];
  d3["output"] = json::parse(R"({"images": "both", "video": true, "fps": 30, "crf": 20})");
  d2["preview"] = preview;
  d2["output"] = json::parse(R"({"images": "preview", "video": false, "fps": 25, "crf": 18})");
  return {{dir / "dam_break_3d_tiny.json", d3.dump(2)}, {dir / "dam_break_2d_tiny.json", d2.dump(2)}};
}

void collect(const json& v, const json::json_pointer& at, std::vector<json::json_pointer>* out) {
  if (!at.empty()) out->push_back(at);
  if (v.is_object())
    for (auto it = v.begin(); it != v.end(); ++it) collect(*it, at / it.key(), out);
  if (v.is_array())
    for (std::size_t i = 0; i < v.size(); ++i) collect(v[i], at / i, out);
}

constexpr const char* kSentinel = "\"@@SENTINEL@@\"";

// The scene with the value at `at` replaced by raw JSON text (which may be invalid JSON).
std::string with_raw(json doc, const json::json_pointer& at, const std::string& raw) {
  doc[at] = "@@SENTINEL@@";
  std::string text = doc.dump(2);
  text.replace(text.find(kSentinel), std::strlen(kSentinel), raw);
  return text;
}

std::vector<Mutation> mutations_of(const std::string& text) {
  const json doc = json::parse(text);
  std::vector<json::json_pointer> nodes;
  collect(doc, json::json_pointer(), &nodes);
  std::vector<Mutation> out;
  auto add = [&](const std::string& label, std::string t, bool refuse) { out.push_back({label, std::move(t), refuse}); };
  for (const auto& at : nodes) {
    const std::string p = at.to_string();
    const json& v = doc[at];
    // Type changes: no field of the simulation sections takes every type.
    if (!v.is_string()) add(p + " -> string", with_raw(doc, at, "\"wrong\""), true);
    if (!v.is_boolean()) add(p + " -> bool", with_raw(doc, at, "true"), true);
    if (!v.is_object()) add(p + " -> object", with_raw(doc, at, "{\"x\": 1}"), !v.is_null());
    add(p + " -> null", with_raw(doc, at, "null"), false);
    add(p + " -> nested 5000 deep", with_raw(doc, at, std::string(5000, '[') + "1" + std::string(5000, ']')), true);
    if (v.is_number()) {
      add(p + " -> NaN", with_raw(doc, at, "NaN"), true);  // not JSON
      add(p + " -> 1e400 (inf)", with_raw(doc, at, "1e400"), true);
      add(p + " -> -1e400 (-inf)", with_raw(doc, at, "-1e400"), true);
      add(p + " -> 1e300", with_raw(doc, at, "1e300"), false);
      add(p + " -> -1e300", with_raw(doc, at, "-1e300"), false);
      add(p + " -> 1e-300", with_raw(doc, at, "1e-300"), false);
      add(p + " -> -1", with_raw(doc, at, "-1"), false);
      add(p + " -> 0", with_raw(doc, at, "0"), false);
      add(p + " -> 2^64", with_raw(doc, at, "18446744073709551616"), false);
      add(p + " -> -2^63-1", with_raw(doc, at, "-9223372036854775809"), false);
      add(p + " -> 2^63", with_raw(doc, at, "9223372036854775808"), false);
      add(p + " -> [number]", with_raw(doc, at, "[1]"), true);
    }
    if (v.is_string()) {
      add(p + " -> number", with_raw(doc, at, "5"), true);
      add(p + " -> \"\"", with_raw(doc, at, "\"\""), false);
      add(p + " -> non-UTF-8", with_raw(doc, at, "\"ab\xff\xfe\xc3(\""), true);
      add(p + " -> 100k chars", with_raw(doc, at, "\"" + std::string(100000, 'x') + "\""), false);
    }
    if (v.is_array()) {
      add(p + " -> []", with_raw(doc, at, "[]"), false);
      json shorter = v, longer = v;
      if (!v.empty()) {
        shorter.erase(shorter.size() - 1);
        add(p + " one element fewer", with_raw(doc, at, shorter.dump()), false);
      }
      longer.push_back(v.empty() ? json(0) : v.back());
      add(p + " one element more", with_raw(doc, at, longer.dump()), false);
      add(p + " -> [[...]]", with_raw(doc, at, json::array({v}).dump()), false);
    }
    if (v.is_object()) {
      json extra = v;
      extra["no_such_key"] = 1;
      add(p + " unknown key", with_raw(doc, at, extra.dump()), false);
      add(p + " -> {}", with_raw(doc, at, "{}"), false);
    }
    // Missing: the key removed from its parent.
    json removed = doc;
    removed[at.parent_pointer()].is_object() ? (void)removed[at.parent_pointer()].erase(at.back())
                                             : (void)removed[at.parent_pointer()].erase(std::stoul(at.back()));
    add(p + " removed", removed.dump(2), false);
  }
  // Negative sizes: every box and the domain turned inside out.
  for (const auto& at : nodes) {
    const json& v = doc[at];
    if (!v.is_object() || !v.contains("min") || !v.contains("max")) continue;
    json flipped = doc;
    std::swap(flipped[at]["min"], flipped[at]["max"]);
    add(at.to_string() + " min and max swapped", flipped.dump(2), true);
  }
  // Absurd particle counts: a radius of a nanometre, a domain of a light year.
  for (const char* r : {"1e-9", "1e-6", "1e-4"})
    add(std::string("particle_radius ") + r, with_raw(doc, json::json_pointer("/particle_radius"), r), r[3] != '4');
  // Text level: truncations, a stray non-UTF-8 byte, a whole document nested 100000 deep.
  for (int k = 1; k <= 20; ++k) add("truncated " + std::to_string(k), text.substr(0, text.size() * k / 21), true);
  add("0xff byte", text.substr(0, text.size() / 2) + "\xff" + text.substr(text.size() / 2), true);
  add("BOM + latin-1 key", "\xef\xbb\xbf{\"n\xe4me\": 1}", true);
  add("100000 deep", std::string(100000, '[') + std::string(100000, ']'), true);
  add("100000 deep objects", [] {
    std::string s;
    for (int i = 0; i < 100000; ++i) s += "{\"a\":";
    return s + "1" + std::string(100000, '}');
  }(), true);
  add("empty file", "", true);
  add("top-level array", "[" + text + "]", true);
  return out;
}

struct Outcome {
  bool refused = false;
  std::string message;
  std::string problem;  ///< non-empty: a crash-class failure
};

Outcome answer(const std::string& text, const std::string& file) {
  Outcome o;
  try {
    const Scene scene = parse_scene(text, file);
    summarize_scene(scene);
    parse_surface_params(scene);
    // The image stages' sections, parsed as `vslsph render`, `preview` and `run` do.
    render::parse_output_settings(scene);
    render::parse_preview_settings(scene);
    if (scene.dimension == 3) render::parse_render_settings(scene);
  } catch (const InputError& e) {
    o.refused = true;
    o.message = e.what();
    if (e.file() != file) o.problem = "InputError names file '" + e.file() + "'";
    if (e.field().empty() && o.message.find("not valid JSON") == std::string::npos &&
        o.message.find("at the top level") == std::string::npos)
      o.problem = "InputError names no field: " + o.message;
  } catch (const std::exception& e) {
    o.problem = std::string("not an InputError: ") + e.what();
  }
  return o;
}

TEST(SceneCorpus, MutationsOfTheRealScenesAreRefusedClearly) {
  // A cap on memory: an allocation sized from an absurd input fails here
  // instead of swapping the shared machine.
  ASSERT_EQ(test::cap_address_space(rlim_t(6) << 30), "");
  std::size_t tried = 0, refused = 0, must = 0, stage_tried = 0, stage_refused = 0;
  std::vector<std::pair<fs::path, std::string>> bases;
  for (const fs::path& path : real_scenes()) bases.emplace_back(path, slurp(path));
  for (const auto& full : full_stage_scenes()) {
    const Outcome o = answer(full.second, full.first.string());
    ASSERT_FALSE(o.refused) << "the full-sections variant of " << full.first << " must load: " << o.message;
    bases.push_back(full);
  }
  for (const auto& [path, text] : bases) {
    if (answer(text, path.string()).refused) continue;  // the scene itself does not load (missing asset)
    const auto t0 = std::chrono::steady_clock::now();
    for (const Mutation& m : mutations_of(text)) {
      ++tried;
      const Outcome o = answer(m.text, path.string());
      refused += o.refused;
      must += m.must_refuse;
      if (m.label.rfind("/render", 0) == 0 || m.label.rfind("/preview", 0) == 0 || m.label.rfind("/output", 0) == 0) {
        ++stage_tried;
        stage_refused += o.refused;
      }
      EXPECT_TRUE(o.problem.empty()) << path.filename() << ": " << m.label << ": " << o.problem;
      if (m.must_refuse) {
        EXPECT_TRUE(o.refused) << path.filename() << ": " << m.label << " was accepted";
      }
    }
    std::printf("%s: %.1f s\n", path.filename().c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("malformed scenes tried: %zu, refused with an InputError: %zu (%zu must be refused); "
              "in the render, preview and output sections: %zu, %zu refused\n",
              tried, refused, must, stage_tried, stage_refused);
  EXPECT_GE(refused, 500u);
}

}  // namespace
}  // namespace vslsph

namespace vslsph {
namespace {

// A sample of the corpus through the binary: `vslsph check` exits 2 with
// "error: FILE: FIELD: ..." on stderr, and never dies of a signal.
TEST(SceneCorpus, CheckCliAnswersASampleWithExitCode2) {
  const fs::path dir = vslsph::test::temp_path("corpus");
  fs::create_directories(dir);
  const fs::path base = fs::path(VSLSPH_SOURCE_DIR) / "scenes/tests/dam_break_2d_tiny.json";
  const std::vector<Mutation> all = mutations_of(slurp(base));
  int checked = 0;
  for (std::size_t k = 0; k < all.size(); k += all.size() / 24) {
    const Mutation& m = all[k];
    const fs::path file = dir / ("m" + std::to_string(k) + ".json");
    std::ofstream(file, std::ios::binary) << m.text;
    const Outcome in_process = answer(m.text, file.string());
    const fs::path err = dir / "stderr.txt";
    const int status =
        std::system((std::string(VSLSPH_BINARY) + " check " + file.string() + " >/dev/null 2>" + err.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status)) << m.label << ": killed by a signal";
    const std::string text = slurp(err);
    if (in_process.refused) {
      EXPECT_EQ(WEXITSTATUS(status), 2) << m.label << ": " << text;
      EXPECT_EQ(text.rfind("error: " + file.string() + ": ", 0), 0u) << m.label << ": " << text;
    } else {
      EXPECT_EQ(WEXITSTATUS(status), 0) << m.label << ": " << text;
    }
    ++checked;
  }
  EXPECT_GE(checked, 24);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vslsph
