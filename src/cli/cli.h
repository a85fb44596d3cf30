// The pmorph command-line frame: shared options, size parsing, the command registry, progress display.
#ifndef PMORPH_CLI_CLI_H
#define PMORPH_CLI_CLI_H

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pmorph::cli {

/// Bad usage (wrong combination of options, unknown values): exit status 2.
class Usage_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// State shared by every command: global options and the JSON report printed with --json.
struct Context {
  int threads = 0;  // 0: all cores
  std::uint64_t seed = 0;
  bool json = false;
  bool quiet = false;
  nlohmann::json report = nlohmann::json::object();

  /// A callback for the library's long operations: draws a bar on stderr when it is a terminal
  /// (and not --quiet), and returns false after SIGINT so the operation stops cleanly.
  Progress_callback progress(const std::string& label);
  /// A message on stderr unless --quiet.
  void info(const std::string& message) const;
  /// A warning on stderr (always shown).
  void warn(const std::string& message) const;
};

/// True once SIGINT was received; long commands poll it through Context::progress.
bool interrupted();

/// A length given as an absolute value or as a percentage of a reference (the bounding-box diagonal).
struct Size_value {
  double value = 0;
  bool percent = false;
  std::string option;  ///< the option it came from, for errors
  /// The length; Parameter_error when a percentage of `diagonal` is 0 (a one-point cloud), underflows or overflows.
  double resolve(double diagonal) const;
  std::string str() const;
};
/// Parses "0.02" or "2%". Throws Usage_error naming `option` on anything else, zero or negative.
Size_value parse_size(const std::string& text, const std::string& option);

/// Diagonal of the axis-aligned bounding box: the reference of every size given as a percentage.
/// Throws Input_error on an empty cloud.
double bbox_diagonal(const Oriented_point_cloud& cloud);

/// One subcommand: `setup` declares its options on `sub` and returns the action run after parsing.
/// The action returns the exit status (0 success).
struct Command {
  std::string name;
  std::string summary;
  std::function<std::function<int(Context&)>(CLI::App& sub, Context& ctx)> setup;
};
/// Commands register themselves from their own translation unit (static initialisation), so adding
/// a command never edits main.cpp: `static const bool registered = register_command({...});`
bool register_command(Command command);
const std::vector<Command>& registered_commands();

}  // namespace pmorph::cli

#endif  // PMORPH_CLI_CLI_H
