// libFuzzer target for decode_plan_request (src/serve/request.hpp), the
// decoder behind POST /v1/plan: any parts must decode or fail with
// InputError (RequestTooLarge among them). The input is cut into parts at
// each "\n--\n": a part's first line is its field name, the rest its bytes.
#include <cstdint>
#include <string>
#include <vector>

#include "serve/request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<graspcell::FormPart> parts;
  for (std::size_t start = 0; start <= input.size();) {
    std::size_t end = input.find("\n--\n", start);
    if (end == std::string::npos) end = input.size();
    const std::string chunk = input.substr(start, end - start);
    const std::size_t newline = chunk.find('\n');
    graspcell::FormPart part;
    part.name = chunk.substr(0, newline);
    if (newline != std::string::npos) part.content = chunk.substr(newline + 1);
    parts.push_back(std::move(part));
    start = end + 4;
  }
  try {
    graspcell::RequestLimits limits;
    limits.max_top_k = 100;
    graspcell::decode_plan_request(parts, limits);
  } catch (const graspcell::InputError&) {
  }
  return 0;
}
