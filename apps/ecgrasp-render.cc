// ecgrasp-render: scene.json → depth.png, labels.png, boundaries.png, camera.json, object.json,
// robot_base.json, ground_truth.json, through a structured-light (Kinect/Xtion class) sensor model.

#include <cstdio>
#include <iostream>

#include "cli.h"
#include "ecgrasp/scene/render_outputs.h"

namespace {

int Run(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-render --scene SCENE.json --out DIR [--ideal]",
      "Ray casts a scene into a depth image with a structured-light sensor model (projector\n"
      "shadows, axial noise, disparity quantisation, range and grazing-angle limits, dropouts;\n"
      "each switchable in the scene's \"sensor\" section) and writes its ground truth: visible\n"
      "planar faces, convex and concave edges with dihedral angles, occlusion boundaries.",
      "Outputs in DIR: depth.png (uint16, millimetres at depth_scale 0.001, 0 = invalid),\n"
      "labels.png (uint16 shape ids), boundaries.png (uint8: 1 occluding, 2 occluded, 3 projector\n"
      "shadow), camera.json, object.json, robot_base.json (the robot's base pose in the world\n"
      "frame), ground_truth.json.\n"
      "Exit status: 0 on success, 2 on bad arguments or a bad scene file.\n\n"
      "Example:\n"
      "  ecgrasp-render --scene data/scenes/banana/scene.json --out build/scenes/banana");
  args.AddOption("--scene", "FILE", "scene.json to render (required)");
  args.AddOption("--out", "DIR", "output folder, created if needed (required)");
  args.AddFlag("--ideal", "noise-free exact depth: switch every sensor term off");
  if (const auto code = args.ParseOrExitCode("ecgrasp-render", argc, argv)) return *code;
  if (!args.positionals().empty() || !args.Has("--scene") || !args.Has("--out")) {
    std::cerr << "ecgrasp-render: expected --scene FILE and --out DIR (see --help)\n";
    return 2;
  }
  ecgrasp::scene::Scene scene = ecgrasp::scene::ReadSceneFile(args.Get("--scene"));
  if (args.Has("--ideal")) scene.sensor.ideal = true;
  const ecgrasp::scene::RenderSummary s =
      ecgrasp::scene::RenderToDirectory(scene, args.Get("--out"));
  const auto& k = scene.camera.intrinsics;
  std::printf(
      "%s: %dx%d, %d valid pixels (%.1f %%), object %d px, %d faces, %d concave + %d convex "
      "edges; render %.1f ms, ground truth %.1f ms -> %s\n",
      scene.name.c_str(), k.width, k.height, s.valid_pixels,
      100.0 * s.valid_pixels / (k.width * k.height), s.object_pixels, s.faces, s.concave_edges,
      s.convex_edges, 1e3 * s.render_time_s, 1e3 * s.ground_truth_time_s,
      args.Get("--out").c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ecgrasp::cli::Main("ecgrasp-render", argc, argv, Run); }
