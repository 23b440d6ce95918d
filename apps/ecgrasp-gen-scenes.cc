// ecgrasp-gen-scenes: procedural cluttered indoor scenes (desks, bookshelves, kitchen
// counters) with a statically stable target box, written as DIR/<name>/scene.json.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "ecgrasp/scene/scene.h"
#include "ecgrasp/scene/scene_generator.h"

namespace {

int Run(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-gen-scenes --out DIR [options]",
      "Generates cluttered indoor scenes of boxes and cylinders in the spirit of the paper's\n"
      "clutter evaluation (Eppner & Brock 2015, Sec. V-A: office desks, book shelves,\n"
      "kitchens), each with a statically stable box to grasp, a robot base and a QVGA\n"
      "Xtion-like camera that sees the box from above. Scene i is desk, shelf, kitchen in\n"
      "turn; the same --seed gives byte-identical files.",
      "Exit status: 0 on success, 2 on bad arguments or a file that cannot be written.\n\n"
      "Example:\n"
      "  ecgrasp-gen-scenes --count 30 --seed 1 --out build/scenes\n"
      "  ecgrasp-render --scene build/scenes/desk_000/scene.json --out build/scenes/desk_000");
  args.AddOption("--out", "DIR", "write DIR/<name>/scene.json (directories are created)");
  args.AddOption("--count", "N", "number of scenes (default 30)");
  args.AddOption("--seed", "S", "seed of every random choice, an integer >= 0 (default 0)");

  if (const auto code = args.ParseOrExitCode("ecgrasp-gen-scenes", argc, argv)) return *code;
  if (!args.positionals().empty()) {
    std::cerr << "ecgrasp-gen-scenes: unexpected argument \"" << args.positionals()[0]
              << "\" (see --help)\n";
    return 2;
  }
  if (!args.Has("--out")) {
    std::cerr << "ecgrasp-gen-scenes: missing --out DIR (see --help)\n";
    return 2;
  }
  if (args.Get("--out").empty()) {
    std::cerr << "ecgrasp-gen-scenes: --out: expected a directory, got \"\"\n";
    return 2;
  }
  const std::filesystem::path out = args.Get("--out");
  const int count = args.GetInt("--count", 30, 1, 100000);
  const std::uint64_t seed =
      args.Has("--seed") ? ecgrasp::cli::ParseSeed("--seed", args.Get("--seed")) : 0;

  // One scene at a time: written as soon as it is made (100 000 scenes held at once took
  // 1.7 GB before the first was written).
  for (int i = 0; i < count; ++i) {
    const ecgrasp::scene::Scene scene = ecgrasp::scene::GenerateClutterSceneAt(i, seed);
    const std::filesystem::path dir = out / scene.name;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error(dir.string() + ": cannot create directory: " + ec.message());
    const std::filesystem::path file = dir / "scene.json";
    ecgrasp::scene::WriteSceneFile(scene, file.string());

    const Eigen::Vector3d& e = scene.object.extents_m;
    const Eigen::Vector3d p_WO = scene.object.X_WO.translation();
    const Eigen::Vector3d p_WC = scene.camera.X_WC.translation();
    const Eigen::Vector3d line_of_sight = p_WO - p_WC;
    const double depression_deg =
        std::atan2(-line_of_sight.z(), line_of_sight.head<2>().norm()) * 180.0 / M_PI;
    std::printf(
        "%s: %zu primitives, object %.3f x %.3f x %.3f m at (%.3f, %.3f, %.3f), camera %.2f m "
        "at %.0f deg below horizontal -> %s\n",
        scene.name.c_str(), scene.primitives.size(), e.x(), e.y(), e.z(), p_WO.x(), p_WO.y(),
        p_WO.z(), line_of_sight.norm(), depression_deg, file.string().c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ecgrasp::cli::Main("ecgrasp-gen-scenes", argc, argv, Run);
}
