#include "robot/urdf_parse.h"

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include "ecgrasp/io/text_file.h"

namespace ecgrasp::robot::internal {
namespace {

// urdfdom reports parse errors only through console_bridge's global log. This handler
// collects them for the exception message, so the library does not print (STYLE.md).
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!messages_.empty()) messages_ += "; ";
    messages_ += text;
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

class ScopedOutputHandler {
 public:
  explicit ScopedOutputHandler(console_bridge::OutputHandler* handler) {
    console_bridge::useOutputHandler(handler);
  }
  ~ScopedOutputHandler() { console_bridge::restorePreviousOutputHandler(); }
  ScopedOutputHandler(const ScopedOutputHandler&) = delete;
  ScopedOutputHandler& operator=(const ScopedOutputHandler&) = delete;
};

// urdfdom builds its link tree with shared pointers from parent to child links: joints that
// form a cycle make a cycle of them, which is never freed (found by fuzzing). Such a URDF is
// refused here, before urdfdom sees it, and so is XML that is not well-formed: urdfdom's parser
// reads some of it anyway (a cycle hidden behind a broken tag leaked; found by fuzzing too).
// "" if neither (or the XML is for urdfdom to refuse).
std::string LinkCycle(const std::string& urdf_xml) {
  tinyxml2::XMLDocument document;
  if (document.Parse(urdf_xml.c_str(), urdf_xml.size()) != tinyxml2::XML_SUCCESS) {
    return std::string("not well-formed XML (") + document.ErrorName() + " at line " +
           std::to_string(document.ErrorLineNum()) + ")";
  }
  const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return "";
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // link: (joint, parent)
  for (const tinyxml2::XMLElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* parent = joint->FirstChildElement("parent");
    const tinyxml2::XMLElement* child = joint->FirstChildElement("child");
    const char* name = joint->Attribute("name");
    const char* parent_link = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* child_link = child != nullptr ? child->Attribute("link") : nullptr;
    if (name == nullptr || parent_link == nullptr || child_link == nullptr) continue;
    const auto [it, inserted] = parent_of.emplace(child_link, std::make_pair(name, parent_link));
    if (!inserted) {
      return "link '" + io::Printable(child_link, 60) + "' is the child of joints '" +
             io::Printable(it->second.first, 60) + "' and '" + io::Printable(name, 60) + "'";
    }
  }
  // Every link has at most one parent: walking up from any link ends at a root, or goes round.
  for (const auto& entry : parent_of) {
    std::string link = entry.first;
    for (std::size_t steps = 0; parent_of.count(link) != 0; ++steps) {
      if (steps > parent_of.size()) {
        return "the joints form a cycle through link '" + io::Printable(entry.first, 60) + "'";
      }
      link = parent_of.at(link).second;
    }
  }
  return "";
}

}  // namespace

std::string ReadUrdfText(const std::string& path, const char* who) {
  try {
    return io::ReadTextFile(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(who) + ": URDF file " + e.what());
  }
}

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& urdf_xml, const std::string& source_name,
                                        const char* who) {
  if (const std::string cycle = LinkCycle(urdf_xml); !cycle.empty()) {
    throw std::runtime_error(std::string(who) + ": '" + source_name +
                             "' is not a valid URDF: " + cycle);
  }
  urdf::ModelInterfaceSharedPtr model;
  CapturingOutputHandler handler;
  {
    // console_bridge's output handler is one global: parses from several threads (the Python
    // module releases the GIL) take turns, else one restores another's handler gone out of scope.
    static std::mutex console_bridge_handler;
    const std::lock_guard<std::mutex> lock(console_bridge_handler);
    const ScopedOutputHandler scoped(&handler);
    model = urdf::parseURDF(urdf_xml);
  }
  if (model == nullptr) {
    throw std::runtime_error(
        std::string(who) + ": '" + source_name + "' is not a valid URDF" +
        // urdfdom's reasons quote the file: escaped, cut (found by fuzzing).
        (handler.messages().empty() ? "" : ": " + io::Printable(handler.messages(), 300)));
  }
  CheckInertias(*model, source_name, who);
  return model;
}

void CheckInertias(const urdf::ModelInterface& model, const std::string& source_name,
                   const char* who) {
  for (const auto& [name, link] : model.links_) {
    if (link == nullptr || link->inertial == nullptr) continue;
    const urdf::Inertial& in = *link->inertial;
    const std::string& link_name = name;  // a lambda may not capture a structured binding
    auto fail = [&](const std::string& what) {
      throw std::runtime_error(std::string(who) + ": '" + source_name + "': link '" +
                               io::Printable(link_name, 60) + "': inertial: " + what);
    };
    if (!(std::isfinite(in.mass) && in.mass > 0.0 && in.mass <= 1e4)) {
      fail("mass must be in (0, 1e4] kg");
    }
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) fail("the inertia tensor must be finite");
    const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    if (!(moments.minCoeff() > 0.0)) fail("the inertia tensor must be positive definite");
    if (!(moments.maxCoeff() <= 1e4)) fail("principal moments must be at most 1e4 kg m^2");
    // A rigid body's principal moments satisfy the triangle inequality (a + b >= c).
    const double slack = 1e-9 * moments.sum();
    if (moments[0] + moments[1] + slack < moments[2]) {
      fail("the principal moments violate the triangle inequality (no rigid body has them)");
    }
  }
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

CollisionPrimitive ToCollisionPrimitive(const urdf::Geometry& geometry, const std::string& link,
                                        const std::string& source, const std::string& who,
                                        const std::string& supported) {
  CollisionPrimitive primitive;
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      primitive.type = CollisionPrimitive::Type::kBox;
      primitive.half_extents_m = 0.5 * Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      return primitive;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      primitive.type = CollisionPrimitive::Type::kCylinder;
      primitive.radius_m = cylinder.radius;
      primitive.length_m = cylinder.length;
      return primitive;
    }
    case urdf::Geometry::SPHERE:
      primitive.type = CollisionPrimitive::Type::kSphere;
      primitive.radius_m = static_cast<const urdf::Sphere&>(geometry).radius;
      return primitive;
    default:
      throw std::invalid_argument(who + ": link '" + link + "' in '" + source +
                                  "' has a mesh collision; only " + supported);
  }
}

}  // namespace ecgrasp::robot::internal
