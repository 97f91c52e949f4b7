#include "penumbra/skeleton/node.hpp"

namespace penumbra {

std::string_view to_string(NodeType t) {
  switch (t) {
  case NodeType::VV:
    return "VV";
  case NodeType::VEE:
    return "VEE";
  case NodeType::E4:
    return "E4";
  case NodeType::FvE:
    return "FvE";
  case NodeType::FEE:
    return "FEE";
  case NodeType::FF:
    return "FF";
  }
  return "?";
}

bool Node::is_rational() const {
  for (const QuadraticNumber* c : {&point.x, &point.y, &point.z, &direction.x, &direction.y, &direction.z})
    if (!c->is_rational()) return false;
  return true;
}

std::uint64_t NodeCounts::total() const {
  std::uint64_t n = 0;
  for (std::uint64_t c : by_type) n += c;
  return n;
}

} // namespace penumbra
