// libFuzzer target for decode_plan_request and decode_execute_request
// (src/serve/request.hpp), the decoders behind POST /v1/plan and POST
// /v1/execute: any parts must decode or fail with
// InputError (RequestTooLarge among them). The input is cut into parts at
// each "\n--\n": a part's first line is its field name and, after a space,
// its file name; the rest is its bytes.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_requests.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<graspcell::FormPart> parts;
  for (std::size_t start = 0; start <= input.size();) {
    std::size_t end = input.find("\n--\n", start);
    if (end == std::string::npos) end = input.size();
    const std::string chunk = input.substr(start, end - start);
    const std::size_t newline = chunk.find('\n');
    graspcell::FormPart part;
    const std::string head = chunk.substr(0, newline);
    const std::size_t space = head.find(' ');
    part.name = head.substr(0, space);
    if (space != std::string::npos) part.filename = head.substr(space + 1);
    if (newline != std::string::npos) part.content = chunk.substr(newline + 1);
    parts.push_back(std::move(part));
    start = end + 4;
  }
  graspcell::fuzz::decode_requests(parts);
  return 0;
}
