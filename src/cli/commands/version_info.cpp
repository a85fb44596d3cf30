// `pmorph version`: library version and the build's capabilities, for bug reports.
#include "cli.h"

#include <pmorph/version.h>

#include <iostream>
#include <thread>

namespace pmorph::cli {
namespace {
const bool registered = register_command(
    {"version", "Print the version and build capabilities", [](CLI::App&, Context&) {
       return std::function<int(Context&)>([](Context& ctx) {
         ctx.report["version"] = pmorph::version();
#ifdef CGAL_LINKED_WITH_TBB
         ctx.report["tbb"] = true;
#else
         ctx.report["tbb"] = false;
#endif
         ctx.report["hardware_threads"] = std::thread::hardware_concurrency();
         if (!ctx.json) std::cout << "pmorph " << pmorph::version() << '\n';
         return 0;
       });
     }});
}  // namespace
}  // namespace pmorph::cli
