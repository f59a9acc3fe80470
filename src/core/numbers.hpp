#pragma once
/// Numbers as text: what graspcell writes into YAML and text files.
#include <string>

namespace graspcell {

/// The shortest decimal text that parses back (std::strtod, YAML, JSON) to
/// exactly `v`: 0.236 -> "0.236", 0.1 + 0.2 -> "0.30000000000000004",
/// 5e-324 -> "5e-324", 2.0 -> "2". Non-finite values give "inf", "-inf", "nan".
std::string format_shortest(double v);

}  // namespace graspcell
