// Running the built pmorph command from tests, as a user would: one fixture base for every CLI test.
#ifndef PMORPH_TEST_CLI_TEST_H
#define PMORPH_TEST_CLI_TEST_H

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pmorph_test {

struct Cli_run {
  int status = -1;  ///< exit status, -1 when the command did not exit normally
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The unit cube [0, 1]^3 as an OFF file's text: 8 shared vertices, 12 outward triangles.
inline constexpr const char* unit_cube_off =
    "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
    "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";

/// A fresh temporary directory per test (removed afterwards) and `pmorph <args>` run in a shell, its
/// standard output and error captured in that directory.
class Cli_test : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("pmorph_" + std::string(info->test_suite_name()) + "_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  /// Arguments go through the shell: the caller quotes paths where needed.
  Cli_run run(const std::string& args) const {
    const std::string command = std::string("'") + PMORPH_CLI_PATH + "' " + args + " >'" + file("stdout") +
                                "' 2>'" + file("stderr") + "'";
    Cli_run r;
    const int raw = std::system(command.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(file("stdout"));
    r.err = slurp(file("stderr"));
    return r;
  }
  /// The exit status only, and optionally the standard output.
  int run_status(const std::string& args, std::string* out = nullptr) const {
    Cli_run r = run(args);
    if (out) *out = r.out;
    return r.status;
  }

  std::filesystem::path dir_;
};

}  // namespace pmorph_test

#endif  // PMORPH_TEST_CLI_TEST_H
