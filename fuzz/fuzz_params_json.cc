// Parameter files: the pipeline's (--params) and the simulator's physics.
#include "ecgrasp/pipeline/plan_from_depth.h"
#include "ecgrasp/sim/physics_params.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = ecgrasp::fuzz::Text(data, size);
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    const auto params = ecgrasp::pipeline::ParsePipelineParams(text, "params.json");
    // What parses prints and parses back.
    ecgrasp::pipeline::ParsePipelineParams(ecgrasp::pipeline::FormatPipelineParams(params),
                                           "printed");
  });
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors(
      [&] { ecgrasp::sim::ParsePhysicsParams(text, "physics.json"); });
  return 0;
}
