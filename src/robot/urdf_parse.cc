#include "robot/urdf_parse.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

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

}  // namespace

std::string ReadUrdfText(const std::string& path, const char* who) {
  std::ifstream file(path);
  if (!file) {
    throw std::runtime_error(std::string(who) + ": cannot open URDF file '" + path + "'");
  }
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) {
    throw std::runtime_error(std::string(who) + ": cannot read URDF file '" + path + "'");
  }
  return text.str();
}

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& urdf_xml, const std::string& source_name,
                                        const char* who) {
  urdf::ModelInterfaceSharedPtr model;
  CapturingOutputHandler handler;
  {
    const ScopedOutputHandler scoped(&handler);
    model = urdf::parseURDF(urdf_xml);
  }
  if (model == nullptr) {
    throw std::runtime_error(std::string(who) + ": '" + source_name + "' is not a valid URDF" +
                             (handler.messages().empty() ? "" : ": " + handler.messages()));
  }
  return model;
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

}  // namespace ecgrasp::robot::internal
