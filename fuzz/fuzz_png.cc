// Depth PNGs (io::ReadPngSize, then io::ReadPng, as LoadPlanInputs reads them).
#include "ecgrasp/io/png_image.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ecgrasp::fuzz::WriteInput(data, size, ".png");
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    ecgrasp::io::ReadPngSize(path);
    ecgrasp::io::ReadPng(path);
  });
  return 0;
}
