/// format_shortest: the shortest text that reads back as the same double.
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <string>

#include "core/numbers.hpp"

namespace graspcell {
namespace {

double parsed(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

TEST(FormatShortest, RoundTripsExactlyInTheShortestText) {
  struct Case {
    double value;
    const char* text;  // the shortest decimal that parses back to `value`
  };
  const Case cases[] = {
      {0.236, "0.236"},
      {0.1 + 0.2, "0.30000000000000004"},  // not 0.3: that is another double
      {1e-300, "1e-300"},
      {5e-324, "5e-324"},                  // the smallest subnormal
      {1.0 / 3.0, "0.3333333333333333"},
      {2.0, "2"},
      {-0.5, "-0.5"},
      {0.0, "0"},
      {std::numeric_limits<double>::max(), "1.7976931348623157e+308"},
  };
  for (const Case& c : cases) {
    const std::string text = format_shortest(c.value);
    EXPECT_EQ(text, c.text);
    EXPECT_EQ(parsed(text), c.value) << text;
  }
}

// 236 * 0.001 is not the double nearest 0.236: its shortest text shows it.
TEST(FormatShortest, ShowsADoubleThatIsNotTheDecimalItLooksLike) {
  EXPECT_EQ(format_shortest(236 * 0.001), "0.23600000000000002");
  EXPECT_EQ(format_shortest(236 / 1000.0), "0.236");
}

}  // namespace
}  // namespace graspcell
