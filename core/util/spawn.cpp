// run_program: posix_spawnp with an argument vector and redirected standard streams.
#include "core/util/spawn.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

#include "core/util/error.h"

extern char** environ;

namespace furrow {

namespace {

// Owns the posix_spawn file actions so every exit path destroys them.
struct FileActions {
  posix_spawn_file_actions_t actions{};
  FileActions() { posix_spawn_file_actions_init(&actions); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
};

}  // namespace

int run_program(const std::vector<std::string>& argv, const SpawnOptions& options) {
  require(!argv.empty() && !argv.front().empty(), "run_program: no program given");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  FileActions fa;
  const std::string out = options.stdout_path.empty() ? std::string("/dev/null") : options.stdout_path.string();
  posix_spawn_file_actions_addopen(&fa.actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa.actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (options.stderr_to_stdout)
    posix_spawn_file_actions_adddup2(&fa.actions, 1, 2);
  else
    posix_spawn_file_actions_addopen(&fa.actions, 2, "/dev/null", O_WRONLY, 0);

  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], &fa.actions, nullptr, args.data(), environ);
  if (rc != 0) throw Error("cannot start " + argv.front() + ": " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("lost track of " + argv.front() + ": " + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

}  // namespace furrow
