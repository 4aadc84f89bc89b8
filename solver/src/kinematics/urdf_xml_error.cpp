#include "kinematics/urdf_xml_error.hpp"

#include <string_view>

#include <tinyxml2.h>

namespace dockplan::solver::internal {
namespace {

std::string_view what_is_wrong(tinyxml2::XMLError error) {
  switch (error) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT: return "the file holds no XML element";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      return "an element is not closed (is the file cut short?) or closed by another tag";
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE: return "an attribute is not written name=\"value\"";
    case tinyxml2::XML_ERROR_PARSING_ELEMENT: return "an element's tag is not well formed";
    case tinyxml2::XML_ERROR_PARSING_TEXT: return "text is not well formed";
    case tinyxml2::XML_ERROR_PARSING_COMMENT: return "a comment is not closed";
    case tinyxml2::XML_ERROR_PARSING_CDATA: return "a CDATA section is not closed";
    case tinyxml2::XML_ERROR_PARSING_DECLARATION: return "the <?xml ...?> declaration is not well formed";
    case tinyxml2::XML_ERROR_PARSING_UNKNOWN: return "a <!...> construct is not well formed";
    // tinyxml2 9 reports an element still open at the end of the file as a plain parsing error.
    case tinyxml2::XML_ERROR_PARSING: return "an element is still open at the end of the file (is the file cut short?)";
    default: return "not well-formed XML";
  }
}

// tinyxml2 names the element it was in at the end of ErrorStr(): "...: XMLElement name=origin".
std::string element_of(const char* error_text) {
  const std::string_view text = error_text == nullptr ? "" : error_text;
  constexpr std::string_view kName = "XMLElement name=";
  const auto at = text.rfind(kName);
  if (at == std::string_view::npos) return {};
  std::string_view name = text.substr(at + kName.size());
  name = name.substr(0, name.find_first_of(" \n"));
  std::string element;
  if (!name.empty()) element.append("<").append(name).append(">");
  return element;
}

}  // namespace

std::string urdf_xml_error(const std::string& text) {
  tinyxml2::XMLDocument document;
  const tinyxml2::XMLError error = document.Parse(text.data(), text.size());
  if (error == tinyxml2::XML_SUCCESS) return {};
  std::string where = "line ";
  where.append(std::to_string(document.ErrorLineNum()));
  if (const std::string element = element_of(document.ErrorStr()); !element.empty()) {
    where.append(", ").append(element);
  }
  where.append(": ").append(what_is_wrong(error)).append(" (");
  return where.append(tinyxml2::XMLDocument::ErrorIDToName(error)).append(")");
}

}  // namespace dockplan::solver::internal
