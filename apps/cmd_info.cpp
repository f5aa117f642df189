// vslsph info FILE: grids, attributes, voxel size, bounds and counts of a VDB or PLY file.
#include <fmt/format.h>

#include "apps/cli.h"
#include "surface/file_info.h"

namespace vslsph::cli {

Command add_info_command(CLI::App& app) {
  auto* sub = app.add_subcommand("info", "Print the grids/attributes, voxel size, bounds and active voxel or "
                                         "point counts of a VDB file, or the elements and bounds of a PLY file");
  auto files = std::make_shared<std::vector<std::string>>();
  sub->add_option("file", *files, "VDB or PLY file(s)")->required()->check(CLI::ExistingFile);
  return {sub, [files] {
            for (const std::string& f : *files) fmt::print("{}", format_file_info(inspect_file(f)));
            return int(kOk);
          }};
}

}  // namespace vslsph::cli
