// `pmorph bench-collision MODEL...`: the TLDI paper's benchmark (Sec. 7) with the k-d tree baseline.
#include "camera_options.h"
#include "cli.h"

#include <pmorph/collision/collision_benchmark.h>

#include <iostream>
#include <sstream>

namespace pmorph::cli {
namespace {

struct Bench_options {
  Collision_benchmark_options run;
  std::string rhos = "1,0.5,0.25,0.1,0.05,0.01,0.005";
  std::string sizes = "36000,173000,544000,1000000,2000000";
  std::string parts = "accuracy,scaling,table3,noise";
  std::string resolutions = "256,512,1024";
  bool no_baseline = false;
  bool no_diagnosis = false;
};

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  const std::size_t count = std::size_t(std::count(text.begin(), text.end(), ',')) + 1;
  return parse_numbers(text, count, option);
}

const bool registered = register_command(
    {"bench-collision", "The TLDI paper's collision benchmark (FN/FP per rho, timings, scaling, noise)",
     [](CLI::App& sub, Context&) {
       auto options = std::make_shared<Bench_options>();
       sub.add_option("models", options->run.models, "Triangle meshes (two copies of each collide)")->required();
       sub.add_option("--distances", options->run.distances, "Distances d_i = 3 - 0.1 i")->capture_default_str();
       sub.add_option("--steps", options->run.steps, "Rotation steps about y and z")->capture_default_str();
       sub.add_option("--rho", options->rhos, "Compression factors, comma-separated")->capture_default_str();
       sub.add_option("--resolution", options->run.resolution, "Image size")->capture_default_str();
       sub.add_option("--points", options->run.points, "Sample this many points per model (0: mesh vertices)")
           ->capture_default_str();
       sub.add_option("--sizes", options->sizes, "Scaling study sizes (empty: skip)")->capture_default_str();
       sub.add_option("--reduced-steps", options->run.reduced_steps, "Rotation steps of Table 3 and the noise study")
           ->capture_default_str();
       sub.add_option("--output-dir", options->run.output_directory, "Where the CSV files go")->capture_default_str();
       sub.add_option("--parts", options->parts, "Parts to run: accuracy, scaling, table3, noise (comma-separated)")
           ->capture_default_str();
       sub.add_option("--table3-resolutions", options->resolutions, "Resolutions of Table 3 (comma-separated)")
           ->capture_default_str();
       sub.add_flag("--no-baseline", options->no_baseline, "Skip the k-d tree baseline");
       sub.add_flag("--oriented-splats,!--cylinders", options->run.oriented_splats,
                    "Oriented splats (normals fitted to the 10 nearest neighbours; default), or the paper's "
                    "view-aligned cylinders (--cylinders)");
       sub.add_option("--timed-frames", options->run.timed_frames,
                      "Frames timed per distance (Table 2, Fig. 10); the accuracy answers every case")
           ->capture_default_str()
           ->check(CLI::PositiveNumber);
       sub.add_flag("--no-diagnosis", options->no_diagnosis,
                    "Skip the ray-cast classification of the wrong cases (misses CSV keeps the transforms)");
       return std::function<int(Context&)>([options](Context& ctx) {
         options->run.compression_factors = parse_list(options->rhos, "--rho");
         options->run.scaling_sizes.clear();
         if (!options->sizes.empty())
           for (double n : parse_list(options->sizes, "--sizes")) {
             if (!(n >= 100)) throw Usage_error("--sizes: each size must be at least 100");
             options->run.scaling_sizes.push_back(std::size_t(n));
           }
         options->run.parts.clear();
         for (std::size_t begin = 0; begin <= options->parts.size();) {
           const std::size_t end = std::min(options->parts.find(',', begin), options->parts.size());
           const std::string part = options->parts.substr(begin, end - begin);
           if (part != "accuracy" && part != "scaling" && part != "table3" && part != "noise")
             throw Usage_error("--parts: unknown part '" + part + "' (accuracy, scaling, table3, noise)");
           options->run.parts.push_back(part);
           begin = end + 1;
         }
         options->run.table3_resolutions.clear();
         for (double r : parse_list(options->resolutions, "--table3-resolutions")) {
           if (!(r >= 1 && r <= 16384)) throw Usage_error("--table3-resolutions: each must be in [1, 16384]");
           options->run.table3_resolutions.push_back(int(r));
         }
         options->run.baseline = !options->no_baseline;
         options->run.diagnose_misses = !options->no_diagnosis;
         options->run.seed = ctx.seed;
         options->run.callback = ctx.progress("bench");
         std::ostringstream tables;
         run_collision_benchmark(options->run, ctx.json ? static_cast<std::ostream&>(tables) : std::cout);
         if (ctx.json) ctx.report["tables"] = tables.str();
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
