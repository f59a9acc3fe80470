#include "plan/elimination.hpp"

#include <array>
#include <utility>

namespace graspcell {
namespace {

/// Every reason with its name, in enumerator order.
constexpr std::array<std::pair<Elimination, const char*>, 9> kEliminationNames = {{
    {Elimination::DegenerateSegment, "degenerate_segment"},
    {Elimination::Collision, "collision"},
    {Elimination::ApproachCollision, "approach_collision"},
    {Elimination::UnseenApproach, "unseen_approach"},
    {Elimination::LiftCollision, "lift_collision"},
    {Elimination::NoContact, "no_contact"},
    {Elimination::Clearance, "clearance"},
    {Elimination::BelowMinScore, "below_min_score"},
    {Elimination::Pruned, "pruned"},
}};

}  // namespace

const char* name(Elimination elimination) {
  return kEliminationNames.at(static_cast<std::size_t>(elimination)).second;
}

std::optional<Elimination> elimination_from_name(std::string_view text) {
  for (const auto& [elimination, elimination_name] : kEliminationNames) {
    if (text == elimination_name) return elimination;
  }
  return std::nullopt;
}

}  // namespace graspcell
