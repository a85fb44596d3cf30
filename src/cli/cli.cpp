#include "cli.h"

#include <pmorph/render/camera.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace pmorph::cli {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }
struct Sigint_installer {
  Sigint_installer() { std::signal(SIGINT, on_sigint); }
} const sigint_installer;

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace

bool interrupted() { return g_interrupted.load(); }

bool register_command(Command command) {
  registry().push_back(std::move(command));
  return true;
}

const std::vector<Command>& registered_commands() {
  auto& commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  return commands;
}

void Context::info(const std::string& message) const {
  if (!quiet) std::cerr << message << '\n';
}

void Context::warn(const std::string& message) const { std::cerr << "warning: " << message << '\n'; }

Progress_callback Context::progress(const std::string& label) {
  const bool draw = !quiet && isatty(STDERR_FILENO);
  auto start = std::chrono::steady_clock::now();
  return [draw, label, start](double fraction) {
    if (draw) {
      const int width = 30;
      const int filled = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
      double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\r%-12s [%s%s] %5.1f%% %6.1fs", label.c_str(), std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), 100.0 * fraction, seconds);
      if (fraction >= 1.0) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    }
    return !g_interrupted.load();
  };
}

double bbox_diagonal(const Oriented_point_cloud& cloud) {
  Vector3 lo, hi;
  bounding_box({&cloud}, lo, hi);
  return (hi - lo).norm();
}

double Size_value::resolve(double diagonal) const {
  if (!percent) return value;
  const double length = value * diagonal / 100.0;
  if (!(length > 0) || !std::isfinite(length))
    throw Parameter_error(option + ": " + str() + " of the bounding-box diagonal " + std::to_string(diagonal) +
                      " is not a usable length");
  return length;
}

std::string Size_value::str() const {
  std::ostringstream out;
  out << std::setprecision(17) << value << (percent ? "%" : "");
  return out.str();
}

Size_value parse_size(const std::string& text, const std::string& option) {
  Size_value size;
  size.option = option;
  std::string number = text;
  if (!number.empty() && number.back() == '%') {
    size.percent = true;
    number.pop_back();
  }
  std::size_t used = 0;
  try {
    size.value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (number.empty() || used != number.size() || !std::isfinite(size.value))
    throw Usage_error(option + ": expected a length such as 0.02 or 2% (of the bounding-box diagonal), got '" +
                      text + "'");
  if (size.value <= 0) throw Usage_error(option + ": must be positive, got '" + text + "'");
  return size;
}

}  // namespace pmorph::cli
