// Runs the real furrow executable the way a user or a script does, for the CLI tests: one shared
// helper instead of a copy in each test file. No display, and a private HOME and XDG folders so a
// test never reads or writes the developer's settings.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace furrow::test {

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

inline CliRun run_furrow(const std::string& args) {
  const std::filesystem::path home =
      std::filesystem::temp_directory_path() / ("furrow-cli-home-" + std::to_string(::getpid()));
  std::filesystem::create_directories(home);
  const std::string cmd = "env -u DISPLAY HOME=" + home.string() + " XDG_DATA_HOME= XDG_CONFIG_HOME= '" FURROW_BINARY "' " +
                          args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace furrow::test
