// Replays every fuzz seed and every past fuzz finding (tests/fuzz/corpus/<target>/ and
// tests/fuzz/regressions/<target>/) through the same entries the fuzzers use, so the normal and
// sanitizer test runs catch a reader that regresses on an input the fuzzers once broke it with.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/fuzz/fuzz_entries.h"

namespace furrow::fuzz {
namespace {

namespace fs = std::filesystem;

TEST(FuzzReplay, EverySeedAndFindingIsAResultOrAFurrowError) {
  const fs::path root = fs::path(FURROW_TEST_DATA_DIR).parent_path() / "fuzz";
  int replayed = 0;
  for (const Target& t : targets()) {
    int seeds = 0;
    for (const char* kind : {"corpus", "regressions"}) {
      const fs::path dir = root / kind / t.name;
      if (!fs::is_directory(dir)) continue;
      for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        std::ifstream in(e.path(), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        SCOPED_TRACE(e.path().string());
        EXPECT_NO_THROW(t.entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
        ++seeds;
        ++replayed;
      }
    }
    EXPECT_GT(seeds, 0) << "fuzz target '" << t.name << "' has no seeds in tests/fuzz/corpus/" << t.name;
  }
  EXPECT_GT(replayed, 0);
}

}  // namespace
}  // namespace furrow::fuzz
