// Colour factor presets and SPEC parsing.
#include <gtest/gtest.h>

#include "core/seg/color_index.h"
#include "core/util/error.h"

namespace furrow::seg {

TEST(ColorIndex, PresetWeights) {
  const Factor f = parse_factor("4B-3R-2G");
  EXPECT_EQ(f.r, -3);
  EXPECT_EQ(f.g, -2);
  EXPECT_EQ(f.b, 4);
  const Factor exg = parse_factor("exg");
  EXPECT_EQ(exg.r, -1);
  EXPECT_EQ(exg.g, 2);
  EXPECT_EQ(exg.b, -1);
  // ExG - ExR = (2G - R - B) - (1.4R - G) = 3G - 2.4R - B
  const Factor d = parse_factor("ExG-ExR");
  EXPECT_DOUBLE_EQ(d.r, -2.4);
  EXPECT_DOUBLE_EQ(d.g, 3);
  EXPECT_DOUBLE_EQ(d.b, -1);
  // CIVE is negated so plants (low CIVE) are the high side.
  const Factor c = parse_factor("CIVE");
  EXPECT_DOUBLE_EQ(c.g, 0.811);
  EXPECT_EQ(parse_factor("G>R&G>B").kind, FactorKind::GreenDominant);
  EXPECT_EQ(presets().size(), 6u);
}

TEST(ColorIndex, WeightsAndFormulaSpecs) {
  const Factor f = parse_factor("-3,-2,4");
  EXPECT_EQ(f.name, "4B-3R-2G");
  const Factor g = parse_factor("5B-3R-3G");
  EXPECT_EQ(g.r, -3);
  EXPECT_EQ(g.g, -3);
  EXPECT_EQ(g.b, 5);
  EXPECT_EQ(factor_to_string(g), "5B-3R-3G");
  EXPECT_EQ(factor_to_string(parse_factor("2G-R-B")), "2G-R-B");
  EXPECT_EQ(factor_to_string(parse_factor("1,-1,0")), "R-G");
  EXPECT_TRUE(parse_factor("1, -1, 0").is_small_integer());
  EXPECT_FALSE(parse_factor("CIVE").is_small_integer());
}

TEST(ColorIndex, BadSpecsSayWhatIsAccepted) {
  try {
    parse_factor("purple");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("4B-3R-2G"), std::string::npos);
  }
  EXPECT_THROW(parse_factor("1,2"), Error);
  EXPECT_THROW(parse_factor("1,2,3,4"), Error);
  EXPECT_THROW(parse_factor("0,0,0"), Error);
  EXPECT_THROW(parse_factor("1,x,3"), Error);
}

}  // namespace furrow::seg
