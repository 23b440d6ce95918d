// scene.json (scene::ParseScene); a scene that parses is rendered too when its camera is small,
// so that the renderer meets what the parser lets through.
#include "ecgrasp/scene/renderer.h"
#include "ecgrasp/scene/scene.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    const ecgrasp::scene::Scene s =
        ecgrasp::scene::ParseScene(ecgrasp::fuzz::Text(data, size), "scene.json");
    if (static_cast<long long>(s.camera.intrinsics.width) * s.camera.intrinsics.height <= 4096) {
      ecgrasp::scene::Render(s);
    }
  });
  return 0;
}
