// Preset files with wrong types or values are refused naming the preset and the key; before, a
// string where a number belongs read as 0 and threshold errors did not say which file.
#include <gtest/gtest.h>

#include <string>

#include "core/seg/preset_io.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

const std::string kPreset =
    "%YAML:1.0\n"
    "furrow_preset: 1\n"
    "factor: \"5B-3R-3G\"\n"
    "kind: linear\n"
    "weights_rgb: [ -3., -3., 5. ]\n"
    "offset: 0.\n"
    "range: clamp\n"
    "threshold: \"local:9x9:1.5\"\n"
    "morphology: open-close\n"
    "morph_kernel_px: 7\n";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expect_refused(const std::string& text, const std::string& needle) {
  try {
    decode_preset(text, "my-preset.yaml");
    ADD_FAILURE() << "accepted; expected an error mentioning " << needle;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("my-preset.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << "expected '" << needle << "' in: " << m;
  }
}

TEST(PresetIoValidation, TheBaseReads) {
  const SegmentOptions o = decode_preset(kPreset, "my-preset.yaml");
  EXPECT_EQ(o.factor.b, 5);
  EXPECT_EQ(o.morph_kernel_px, 7);
  EXPECT_EQ(o.threshold.window_cols, 9);
  EXPECT_EQ(o.flatten_light_sigma_px, 0.0);  // presets written before light flattening: off
  EXPECT_EQ(decode_preset(kPreset + "flatten_light_sigma_px: 16.\n", "my-preset.yaml").flatten_light_sigma_px, 16.0);
  EXPECT_EQ(o.smooth_sigma_px, 0.0);  // presets written before smoothing: off
  EXPECT_EQ(decode_preset(kPreset + "smooth_sigma_px: 0.5\n", "my-preset.yaml").smooth_sigma_px, 0.5);
}

// NUL bytes are refused outright (OpenCV 4.6's in-memory parser, the reader before, read past the end on them).
TEST(PresetIoValidation, WrongTypesAndValuesNameTheKey) {
  expect_refused(with(kPreset, "morph_kernel_px: 7", "morph_kernel_px: seven"), "morph_kernel_px must be an integer");
  expect_refused(with(kPreset, "morph_kernel_px: 7", "morph_kernel_px: 0"), "morph_kernel_px is 0, outside 1..255");
  expect_refused(with(kPreset, "offset: 0.", "offset: .nan"), "offset is .nan: it must be a finite number");
  expect_refused(with(kPreset, "[ -3., -3., 5. ]", "[ -3., \"x\", 5. ]"), "weights_rgb[1] must be a number");
  expect_refused(with(kPreset, "[ -3., -3., 5. ]", "[ -3., 5. ]"), "weights_rgb must be a list of 3 numbers");
  expect_refused(with(kPreset, "\"local:9x9:1.5\"", "\"local:9y9\""), "threshold is wrong");
  expect_refused(with(kPreset, "threshold: \"local:9x9:1.5\"", "threshold: 128"), "threshold is wrong");
  expect_refused(with(kPreset, "range: clamp", "range: stretch"), "range is wrong");
  expect_refused(kPreset + "flatten_light_sigma_px: -4.\n", "flatten_light_sigma_px must be 0 (off) or a blur sigma");
  expect_refused(kPreset + "flatten_light_sigma_px: .nan\n", "flatten_light_sigma_px is .nan");
  expect_refused(kPreset + "smooth_sigma_px: -0.5\n", "smooth_sigma_px must be 0 (off) or a blur sigma in (0, 10]");
  expect_refused(kPreset + "smooth_sigma_px: 11\n", "smooth_sigma_px must be 0 (off) or a blur sigma in (0, 10]");
  expect_refused(kPreset + "smooth_sigma_px: .inf\n", "smooth_sigma_px is .inf");
  expect_refused(kPreset + "smooth_sigma_px: .nan\n", "smooth_sigma_px is .nan");
  expect_refused(with(kPreset, "kind: linear", "kind: 3"), "kind must be linear or green_dominant, got 3");
  expect_refused("%YAML:1.0\nfoo: [1, 2\n", "cannot parse 'my-preset.yaml' as YAML: line 3");
  expect_refused("%YAML:1.0\nweights_rgb: [1, 2, 3]\n", "has no furrow_preset key");
  const char nul[] = "%YAML:1.0\nfurrow_preset: 1\n\0\0";
  expect_refused(std::string(nul, sizeof nul - 1), "holds NUL bytes");
}

}  // namespace
}  // namespace furrow::seg
