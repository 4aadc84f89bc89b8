#pragma once
// Text from files (model, study and sweep names) as SVG character data: a name holding <, & or
// quotes would otherwise end the element or break the document.

#include <string>
#include <string_view>

namespace dockplan::planner::internal {

inline std::string xml_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace dockplan::planner::internal
