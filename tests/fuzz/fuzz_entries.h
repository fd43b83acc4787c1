// The body of every fuzz target: hand the bytes to one reader and accept only a result or a
// furrow::Error. Any other exception, a crash, a sanitizer report or a hang is a finding.
// Shared by the libFuzzer executables (tests/fuzz/CMakeLists.txt) and by the core test that
// replays the seed corpora and past findings on every CI run (tests/core/fuzz_replay_test.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace furrow::fuzz {

using Entry = void (*)(const std::uint8_t* data, std::size_t size);

struct Target {
  std::string name;  // also the folder of its seeds: tests/fuzz/corpus/<name>/
  Entry entry;
};

// Every fuzz target, in one list.
const std::vector<Target>& targets();

// Runs `name`'s entry; returns false when no such target exists.
bool run(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace furrow::fuzz
