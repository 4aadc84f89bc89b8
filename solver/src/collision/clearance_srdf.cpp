// The allowed-collision list: MoveIt SRDF <disable_collisions> entries, parsed with tinyxml2.

#include <algorithm>
#include <string>
#include <vector>

#include <tinyxml2.h>

#include "collision/clearance_body.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"

namespace dockplan::solver {
namespace {

class SrdfReader {
 public:
  SrdfReader(const std::filesystem::path& file, const std::vector<std::string>& links)
      : file_(file), links_(links) {}

  std::vector<AllowedCollision> read(const std::string& robot) {
    if (doc_.LoadFile(file_.c_str()) != tinyxml2::XML_SUCCESS) {
      fail("malformed XML: " + std::string(doc_.ErrorStr()));
    }
    const tinyxml2::XMLElement* root = doc_.RootElement();
    if (root == nullptr || std::string(root->Name()) != "robot") {
      fail("root element is <" + std::string(root ? root->Name() : "") + ">, expected <robot>");
    }
    const char* name = root->Attribute("name");
    if (name != nullptr && robot != name) {
      fail(where(*root) + "<robot name=\"" + name + "\"> describes another robot than the URDF's '" +
           robot + "'");
    }
    for (const char* unsupported : {"disable_default_collisions", "enable_collisions"}) {
      if (const auto* e = root->FirstChildElement(unsupported)) {
        fail(where(*e) + "<" + unsupported + "> is not supported: list the pairs with "
             "<disable_collisions link1=\"..\" link2=\"..\" reason=\"..\"/>");
      }
    }
    std::vector<AllowedCollision> allowed;
    for (const auto* e = root->FirstChildElement("disable_collisions"); e != nullptr;
         e = e->NextSiblingElement("disable_collisions")) {
      allowed.push_back(entry(*e));
    }
    return allowed;
  }

 private:
  AllowedCollision entry(const tinyxml2::XMLElement& e) const {
    AllowedCollision a;
    a.link1 = link_attribute(e, "link1");
    a.link2 = link_attribute(e, "link2");
    const char* reason = e.Attribute("reason");
    a.reason = reason ? reason : "";
    return a;
  }

  std::string link_attribute(const tinyxml2::XMLElement& e, const char* attribute) const {
    const char* value = e.Attribute(attribute);
    if (value == nullptr) fail(where(e) + "<disable_collisions> has no " + attribute + " attribute");
    if (std::find(links_.begin(), links_.end(), value) == links_.end()) {
      fail(where(e) + "<disable_collisions " + attribute + "=\"" + value +
           "\">: the URDF has no link '" + value + "'");
    }
    return value;
  }

  static std::string where(const tinyxml2::XMLElement& e) {
    return "line " + std::to_string(e.GetLineNum()) + ": ";
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError(file_.string() + ": " + what);
  }

  std::filesystem::path file_;
  const std::vector<std::string>& links_;
  tinyxml2::XMLDocument doc_;
};

}  // namespace

std::vector<AllowedCollision> read_allowed_collisions(const std::filesystem::path& srdf,
                                                      const std::string& robot,
                                                      const std::vector<std::string>& links) {
  return SrdfReader(srdf, links).read(robot);
}

}  // namespace dockplan::solver
