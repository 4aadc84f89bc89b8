#pragma once
// Where a URDF's XML is broken. urdfdom parses with TinyXML and reports only TinyXML's message
// ("Error reading Attributes."), without a line; tinyxml2 knows the line and the element.

#include <string>

namespace dockplan::solver::internal {

/// Empty when `text` is well-formed XML; else "line N, <element>: what is wrong (XML_ERROR_…)".
std::string urdf_xml_error(const std::string& text);

}  // namespace dockplan::solver::internal
