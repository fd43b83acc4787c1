// The one place benchmark suites are listed; each suite lives in its own bench_*.cpp file.
#include "tests/bench/bench_suite.h"

namespace furrow::bench {

Suite io_suite();
Suite calibration_suite();
Suite segmentation_suite();
Suite projection_suite();
Suite features_suite();

std::vector<Suite> all_suites() {
  std::vector<Suite> suites;
  suites.push_back(io_suite());
  suites.push_back(calibration_suite());
  suites.push_back(segmentation_suite());
  suites.push_back(projection_suite());
  suites.push_back(features_suite());
  return suites;
}

}  // namespace furrow::bench
