#include "render/output_settings.h"

#include "sim/json_reader.h"

namespace vslsph::render {

OutputSettings parse_output_settings(const Scene& scene) {
  OutputSettings s;
  s.render = scene.dimension == 3;
  s.preview = scene.dimension == 2;
  s.fps = scene.time.fps;
  JsonObject root(scene.json, "", scene.file);
  if (!root.has("output")) return s;
  JsonObject o = root.object("output");
  const std::string images = o.choice("images", "auto", {"auto", "render", "preview", "both"});
  if (images == "render" || images == "both") {
    if (scene.dimension != 3) o.fail("images", "a 2D scene has no surface to render: expected \"preview\" or \"auto\"");
    s.render = true;
    s.preview = images == "both";
  } else if (images == "preview") {
    s.render = false;
    s.preview = true;
  }
  s.video = o.boolean("video", s.video);
  s.fps = o.positive("fps", s.fps);
  s.crf = int(o.integer("crf", s.crf, 0, 51));
  o.finish();
  return s;
}

}  // namespace vslsph::render
