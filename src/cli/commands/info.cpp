// `pmorph info IN`: what a point cloud (or a sampled mesh) contains.
#include "cli.h"
#include "io_options.h"

#include <pmorph/point_cloud_statistics.h>

#include <cstdio>
#include <iostream>

namespace pmorph::cli {
namespace {

struct Info_options {
  std::string input;
  Input_options io;
};

const bool registered = register_command(
    {"info", "Print the number of points, bounding box, diagonal, mean spacing and whether normals are present",
     [](CLI::App& sub, Context&) {
       auto options = std::make_shared<Info_options>();
       sub.add_option("input", options->input, "Point cloud (.ply .xyz .pwn) or mesh (.off .obj .stl, sampled)")
           ->required();
       add_input_options(sub, options->io);
       return std::function<int(Context&)>([options](Context& ctx) {
         // Missing normals are a fact to report here, not a reason to estimate them.
         Input_options io = options->io;
         io.estimate_normals = false;
         Oriented_point_cloud cloud = load_points(ctx, options->input, io);
         Point_cloud_statistics s = compute_statistics(cloud);
         const auto& input = ctx.report["input"];
         const std::string normals = input["normals"];
         ctx.report["bbox"] = {{"min", {s.bbox_min.x(), s.bbox_min.y(), s.bbox_min.z()}},
                               {"max", {s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z()}}};
         ctx.report["diagonal"] = s.diagonal;
         ctx.report["mean_spacing"] = s.mean_spacing;
         ctx.report["max_spacing"] = s.max_spacing;
         ctx.report["duplicate_points"] = s.duplicate_points;
         ctx.report["normals_present"] = normals != "none";
         if (!ctx.json) {
           std::printf("file:          %s (%s)\n", options->input.c_str(), std::string(input["format"]).c_str());
           std::printf("points:        %zu\n", s.points);
           std::printf("normals:       %s\n", normals == "none" ? "absent"
                                            : normals == "file"       ? "present"
                                                                      : "from the mesh's faces");
           std::printf("bounding box:  [%.9g, %.9g, %.9g] - [%.9g, %.9g, %.9g]\n", s.bbox_min.x(), s.bbox_min.y(),
                       s.bbox_min.z(), s.bbox_max.x(), s.bbox_max.y(), s.bbox_max.z());
           std::printf("diagonal:      %.9g\n", s.diagonal);
           std::printf("mean spacing:  %.9g (nearest neighbour; max %.9g)\n", s.mean_spacing, s.max_spacing);
           if (s.duplicate_points) std::printf("duplicates:    %zu points share a position\n", s.duplicate_points);
         }
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
