// run_program passes each argument to the program as it is: a path with quotes, spaces, $(...),
// backticks and ';' reaches the program as one argument and runs nothing.
#include "core/util/spawn.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("furrow-spawn-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Spawn, HostilePathIsOneArgumentAndRunsNothing) {
  const fs::path d = fresh_dir("inject");
  const std::string marker = (d / "INJECTED").string();
  // Each piece would run `touch <marker>` if the string ever reached a shell, quoted or not.
  const std::string hostile = (d / "Bob's captures").string() + "/$(touch " + marker + "1)/`touch " + marker +
                              "2`/x'; touch " + marker + "3; echo '\"; touch " + marker + "4 #";
  const fs::path out = d / "argv.txt";
  // The script prints every argument it gets on its own line between brackets.
  const int rc = furrow::run_program({"/bin/sh", "-c", "for a in \"$@\"; do printf '[%s]\\n' \"$a\"; done", "sh", hostile, "second arg"},
                                     {.stdout_path = out});
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(furrow::io::read_file(out), "[" + hostile + "]\n[second arg]\n");
  for (int i = 1; i <= 4; ++i) EXPECT_FALSE(fs::exists(marker + std::to_string(i))) << "command " << i << " was injected";
}

TEST(Spawn, EchoReceivesAFolderNameWithAQuote) {
  const fs::path d = fresh_dir("echo");
  const fs::path out = d / "out.txt";
  EXPECT_EQ(furrow::run_program({"/bin/echo", "/data/Bob's captures; ls"}, {.stdout_path = out}), 0);
  EXPECT_EQ(furrow::io::read_file(out), "/data/Bob's captures; ls\n");
}

TEST(Spawn, ExitStatusAndMissingProgram) {
  EXPECT_EQ(furrow::run_program({"/bin/sh", "-c", "exit 3"}), 3);
  EXPECT_EQ(furrow::run_program({"false"}), 1);  // looked up in PATH
  EXPECT_THROW(furrow::run_program({"/nonexistent/furrow-no-such-program"}), furrow::Error);
  EXPECT_THROW(furrow::run_program({}), furrow::Error);
}

}  // namespace
