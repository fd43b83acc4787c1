// Starting another program without a shell: the arguments go to the program as they are, so a path
// holding quotes, spaces, `$(...)` or `;` is one argument and never a command.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace furrow {

struct SpawnOptions {
  // Where the program's standard output goes; empty: /dev/null. Standard input reads /dev/null
  // (a file manager must not talk to our terminal).
  std::filesystem::path stdout_path;
  bool stderr_to_stdout = false;  // false: standard error goes to /dev/null
};

// Runs argv[0] (looked up in PATH when it has no '/') with argv as its arguments, waits for it and
// returns its exit status (128 + signal number when a signal ended it, 127 when it could not be
// executed). Throws furrow::Error when argv is empty or the process cannot be created.
int run_program(const std::vector<std::string>& argv, const SpawnOptions& options = {});

}  // namespace furrow
