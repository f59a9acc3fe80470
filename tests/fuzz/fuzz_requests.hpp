#pragma once
// Shared by the request fuzz targets: form parts through both request
// decoders of graspcell serve, which must decode them or throw InputError.
#include <vector>

#include "serve/request.hpp"

namespace graspcell::fuzz {

/// Decodes `parts` as POST /v1/plan and as POST /v1/execute, dropping InputErrors.
inline void decode_requests(const std::vector<FormPart>& parts) {
  RequestLimits limits;
  limits.max_top_k = 100;
  try {
    decode_plan_request(parts, limits);
  } catch (const InputError&) {
  }
  try {
    decode_execute_request(parts, limits);
  } catch (const InputError&) {
  }
}

}  // namespace graspcell::fuzz
