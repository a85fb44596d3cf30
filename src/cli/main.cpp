// pmorph <command> [options]: exit status 0 on success, 1 on bad input, 2 on bad usage, 130 when
// interrupted (SIGINT).
#include "cli.h"

#include <tbb/global_control.h>

#include <iostream>
#include <memory>
#include <thread>

int main(int argc, char** argv) {
  using namespace pmorph::cli;
  CLI::App app{"pmorph: point morphology (dilation, erosion, closing, opening) and TLDI collision "
               "for point clouds"};
  app.set_version_flag("--version", std::string("pmorph ") + PMORPH_VERSION_STRING);
  app.require_subcommand(1);
  Context ctx;
  app.add_option("--threads", ctx.threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 4096));
  app.add_option("--seed", ctx.seed, "Seed of every random choice (same seed, same output)");
  app.add_flag("--json", ctx.json, "Print one JSON object with counts, parameters and timings on stdout");
  app.add_flag("--quiet", ctx.quiet, "No progress bar or messages on stderr");
  app.fallthrough();  // global options may follow the command name

  std::vector<std::pair<CLI::App*, std::function<int(Context&)>>> actions;
  for (const Command& command : registered_commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    sub->footer("Global options --threads N, --seed N, --json and --quiet may come before or after the command.");
    actions.emplace_back(sub, command.setup(*sub, ctx));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 says "A subcommand is required" for a misspelt command: name it instead.
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--threads" || arg == "--seed") {
        ++i;
        continue;
      }
      if (arg.empty() || arg[0] == '-') continue;
      bool known = false;
      for (const Command& command : registered_commands()) known = known || command.name == arg;
      if (!known) {
        std::cerr << "error: unknown command '" << arg << "' (pmorph --help lists them)\n";
        return 2;
      }
      break;
    }
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {  // a size or value rejected by a command's own parser
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }

  std::unique_ptr<tbb::global_control> thread_limit;
  if (ctx.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         static_cast<std::size_t>(ctx.threads));
  try {
    for (auto& [sub, action] : actions) {
      if (!sub->parsed()) continue;
      ctx.report["command"] = sub->get_name();
      int status = action(ctx);
      if (ctx.json) std::cout << ctx.report.dump(2) << std::endl;
      return status;
    }
  } catch (const Usage_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const pmorph::Operation_cancelled& e) {  // SIGINT during reading, sampling, a surface's set-up...
    std::cerr << "warning: interrupted (" << e.what() << "), nothing written\n";
    return 130;
  } catch (const pmorph::Input_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const pmorph::Parameter_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
