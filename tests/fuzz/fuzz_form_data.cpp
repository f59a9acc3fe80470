// libFuzzer target for parse_form_data (src/serve/request.hpp), the parser
// of the multipart/form-data bodies that POST /v1/plan and /v1/execute take,
// with the boundary "b": any bytes must parse or fail with InputError; the
// parts it gives go on to both request decoders, which must do the same.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_requests.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  std::vector<graspcell::FormPart> parts;
  try {
    parts = graspcell::parse_form_data(body, "b", 16);
  } catch (const graspcell::InputError&) {
    return 0;
  }
  graspcell::fuzz::decode_requests(parts);
  return 0;
}
