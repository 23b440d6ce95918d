#include <string>

#include "ecgrasp/core/check.h"
#include "ecgrasp/ece/extractors.h"

namespace ecgrasp::ece {

namespace {

void Check(const Environment& env, const EceParams& params) {
  std::string error;
  ECGRASP_THROW_UNLESS(params.IsValid(&error), "EceParams: " << error);
  ECGRASP_THROW_UNLESS(env.features != nullptr, "ExtractEces: environment without features");
}

}  // namespace

std::vector<Ece> ExtractHandIndependentEces(const Environment& env, const EceParams& params) {
  Check(env, params);
  std::vector<Ece> all;
  for (std::vector<Ece> part :
       {ExtractCaging(env, params), ExtractSliding(env, params), ExtractSurfaceGrasps(env, params),
        ExtractWallGrasps(env, params), ExtractEdgeGrasps(env, params)}) {
    for (Ece& e : part) all.push_back(std::move(e));
  }
  return all;
}

std::vector<Ece> WithPositioning(const Environment& env, const Eigen::Vector3d& p_WH,
                                 const EceParams& params, const std::vector<Ece>& rest) {
  Check(env, params);
  std::vector<Ece> all = ExtractPositioning(env, p_WH, params);
  all.insert(all.end(), rest.begin(), rest.end());
  for (size_t i = 0; i < all.size(); ++i) all[i].id = static_cast<int>(i);
  return all;
}

std::vector<Ece> ExtractEces(const Environment& env, const Eigen::Vector3d& p_WH,
                             const EceParams& params) {
  return WithPositioning(env, p_WH, params, ExtractHandIndependentEces(env, params));
}

}  // namespace ecgrasp::ece
