#include <string>

#include "ecgrasp/core/check.h"
#include "ecgrasp/ece/extractors.h"

namespace ecgrasp::ece {

std::vector<Ece> ExtractEces(const Environment& env, const Eigen::Vector3d& p_WH,
                             const EceParams& params) {
  std::string error;
  ECGRASP_THROW_UNLESS(params.IsValid(&error), "EceParams: " << error);
  ECGRASP_THROW_UNLESS(env.features != nullptr, "ExtractEces: environment without features");
  std::vector<Ece> all;
  for (std::vector<Ece> part : {ExtractPositioning(env, p_WH, params), ExtractCaging(env, params),
                                ExtractSliding(env, params), ExtractSurfaceGrasps(env, params),
                                ExtractWallGrasps(env, params), ExtractEdgeGrasps(env, params)}) {
    for (Ece& e : part) {
      e.id = static_cast<int>(all.size());
      all.push_back(std::move(e));
    }
  }
  return all;
}

}  // namespace ecgrasp::ece
