// How much the crash-safety of atomic saves costs against a plain overwrite of the same bytes.
#include <filesystem>
#include <fstream>

#include "core/io/atomic_file.h"
#include "tests/bench/bench_suite.h"

namespace furrow::bench {

Suite io_suite() {
  Suite s;
  s.name = "io";
  s.description = "atomic save (temp + fsync + rename) of a 64 KiB manifest vs a plain ofstream overwrite";
  s.make_cases = [] {
    auto dir = std::filesystem::temp_directory_path() / "furrow-bench-io";
    std::filesystem::create_directories(dir);
    auto payload = std::make_shared<std::string>(64 * 1024, 'x');
    std::vector<Case> cases;
    // Both are one thread by nature (a single file write); stated as such.
    cases.push_back({"ofstream_overwrite", true, [dir, payload](benchmark::State& st) {
                       for (auto _ : st) {
                         std::ofstream f(dir / "plain.json", std::ios::binary | std::ios::trunc);
                         f.write(payload->data(), static_cast<std::streamsize>(payload->size()));
                       }
                     }, 1});
    cases.push_back({"write_file_atomic", false, [dir, payload](benchmark::State& st) {
                       for (auto _ : st) io::write_file_atomic(dir / "atomic.json", *payload);
                     }, 1});
    return cases;
  };
  s.summary = [](const std::vector<Measured>& m) {
    const double ratio = speedup_over_reference(m, "write_file_atomic", 1);
    return std::vector<std::string>{"atomic_cost=" + std::to_string(ratio > 0 ? 1.0 / ratio : 0.0) +
                                    "x (1 thread; ratio of medians)"};
  };
  return s;
}

}  // namespace furrow::bench
