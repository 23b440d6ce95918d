// Runs ecgrasp-plan as a user would: on a rendered scene folder, and on every kind of bad
// input the issue lists (one-line error naming the file, exit code 2, no crash).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "app_runner.h"
#include "ecgrasp/io/camera_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/io/png_image.h"
#include "ecgrasp/scene/render_outputs.h"
#include "scratch_dir.h"

namespace {

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

// A rendered table_wall folder, made once.
const std::string& SceneDir() {
  static const std::string dir = [] {
    // One folder per process: ctest runs these tests in parallel processes.
    const std::string d = ecgrasp::test::ScratchDir() + "/table_wall";
    ecgrasp::scene::RenderToDirectory(
        ecgrasp::scene::ReadSceneFile(kScenes + "table_wall/scene.json"), d);
    return d;
  }();
  return dir;
}

ecgrasp::test::AppRun Plan(const std::string& arguments) {
  return ecgrasp::test::RunApp("ecgrasp-plan", arguments);
}

TEST(EcgraspPlanAppTest, PlansARenderedSceneAndWritesItsFiles) {
  const std::string out = SceneDir() + "_out";
  std::filesystem::create_directories(out);
  const auto run = Plan(SceneDir() + " --out " + out + "/plans.json --overlay " + out +
                        "/overlay.png --graph " + out + "/graph.dot");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("wall_grasp"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("frame: world from camera pose"), std::string::npos);
  const ecgrasp::io::PlanFile file = ecgrasp::io::ReadPlanFile(out + "/plans.json");
  EXPECT_FALSE(file.plans.empty());
  EXPECT_TRUE(file.start_id.has_value());
  EXPECT_GT(file.timings_s.count("perception"), 0u);
  EXPECT_EQ(file.gravity_source, "camera pose");
  ASSERT_TRUE(file.pose_world_camera.has_value());
  EXPECT_GT(std::filesystem::file_size(out + "/overlay.png"), 1000u);
  EXPECT_EQ(ecgrasp::io::ReadTextFile(out + "/graph.dot").rfind("digraph", 0), 0u);
}

// --check-collisions marks every plan in the listing and in plans.json. In table_wall a plan
// whose hand would touch the measured surface names the place, and it is on the scene's true
// wall or table (the check sees real obstacles, not noise), within a 5 mm octree leaf's
// diagonal.
TEST(EcgraspPlanAppTest, CheckCollisionsMarksEveryPlan) {
  const std::string out = SceneDir() + "_checked";
  std::filesystem::create_directories(out);
  const auto run = Plan(SceneDir() + " --out " + out + "/plans.json --check-collisions");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const ecgrasp::io::PlanFile file = ecgrasp::io::ReadPlanFile(out + "/plans.json");
  ASSERT_FALSE(file.plans.empty());
  ASSERT_EQ(file.collision_checks.size(), file.plans.size());
  const ecgrasp::scene::Scene scene =
      ecgrasp::scene::ReadSceneFile(kScenes + "table_wall/scene.json");
  int free = 0;
  for (std::size_t k = 0; k < file.plans.size(); ++k) {
    const ecgrasp::io::PlanCollisionCheck& c = file.collision_checks[k];
    free += c.free ? 1 : 0;
    EXPECT_EQ(c.hit.empty(), c.free) << c.hit;
    EXPECT_NE(run.output.find(c.free ? "  [collision-free]" : "  [collides: " + c.hit + "]"),
              std::string::npos)
        << run.output;
    if (c.free) continue;
    double x = 0, y = 0, z = 0;
    ASSERT_EQ(std::sscanf(c.hit.substr(c.hit.find('(')).c_str(), "(%lf, %lf, %lf)", &x, &y, &z), 3)
        << c.hit;
    bool on_a_primitive = false;
    for (const ecgrasp::scene::Primitive& p : scene.primitives) {
      const Eigen::Vector3d local = p.X_WP.inverse() * Eigen::Vector3d(x, y, z);
      on_a_primitive |=
          ((local.cwiseAbs() - 0.5 * p.extents_m).array() <= 0.01 + std::sqrt(3.0) * 0.005).all();
    }
    EXPECT_TRUE(on_a_primitive) << c.hit;
  }
  // table_wall: one plan's F3 would reach into the wall (the check path above ran).
  EXPECT_LT(free, static_cast<int>(file.plans.size()));
  EXPECT_NE(run.output.find("collision check: " + std::to_string(free) + " of " +
                            std::to_string(file.plans.size()) + " plans free"),
            std::string::npos)
      << run.output;
}

// The README's quick start shows what scripts/demo prints for the banana scene, with the same
// arguments; it must not go stale (the timings and the "wrote" lines left out, as it says).
TEST(EcgraspPlanAppTest, TheReadmeShowsWhatTheDemoPrints) {
  const std::string readme =
      ecgrasp::io::ReadTextFile(std::string(ECGRASP_SOURCE_DIR) + "/README.md");
  const std::string marker = "it\nprints:\n\n```\n";
  const size_t begin = readme.find(marker);
  ASSERT_NE(begin, std::string::npos);
  const size_t end = readme.find("```", begin + marker.size());
  ASSERT_NE(end, std::string::npos);
  const std::string shown = readme.substr(begin + marker.size(), end - begin - marker.size());

  const std::string dir = ecgrasp::test::ScratchDir() + "/banana";
  ecgrasp::scene::RenderToDirectory(ecgrasp::scene::ReadSceneFile(kScenes + "banana/scene.json"),
                                    dir);
  const auto run = Plan(dir + " --out " + dir + "/plans.json --overlay " + dir +
                        "/overlay.png --graph " + dir + "/graph.dot");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::string printed;
  size_t start = 0;
  while (start < run.output.size()) {
    size_t stop = run.output.find('\n', start);
    if (stop == std::string::npos) stop = run.output.size();
    const std::string line = run.output.substr(start, stop - start);
    if (!line.empty() && line.rfind("time [ms]:", 0) != 0 && line.rfind("wrote ", 0) != 0) {
      printed += line + "\n";
    }
    start = stop + 1;
  }
  EXPECT_EQ(printed, shown);
}

// The plan lines ("  K: 0 positioning -> ... -> N kind") of a summary, without their numbers.
std::vector<std::string> PlanSteps(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const std::size_t colon = line.find(": ");
    if (line.rfind("  ", 0) == 0 && colon != std::string::npos &&
        line.find(" -> ") != std::string::npos) {
      lines.push_back(line.substr(colon + 2));
    }
  }
  return lines;
}

// By default one plan per final grasp, the shortest path to it; --all-paths (or
// search.all_paths) lists every path, the default's among them. table_wall has two paths to
// one of its wall grasps.
TEST(EcgraspPlanAppTest, OnePlanPerFinalGraspUnlessAllPathsAreAsked) {
  const std::string out = SceneDir() + "_paths";
  std::filesystem::create_directories(out);
  const auto best = Plan(SceneDir() + " --out " + out + "/best.json");
  const auto all = Plan(SceneDir() + " --all-paths --out " + out + "/all.json");
  ASSERT_EQ(best.exit_code, 0) << best.output;
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_NE(best.output.find("one per final grasp"), std::string::npos) << best.output;
  EXPECT_NE(all.output.find("every path"), std::string::npos) << all.output;
  const std::vector<std::string> best_lines = PlanSteps(best.output);
  const std::vector<std::string> all_lines = PlanSteps(all.output);
  ASSERT_FALSE(best_lines.empty());
  EXPECT_GT(all_lines.size(), best_lines.size());
  // The default's plans are a subsequence of every path, one per final grasp, each as short as
  // the shortest path to its grasp.
  auto last_ece = [](const std::string& line) { return line.substr(line.rfind(" -> ") + 4); };
  auto length = [](const std::string& line) {
    std::size_t n = 1;
    for (std::size_t at = line.find(" -> "); at != std::string::npos;
         at = line.find(" -> ", at + 1))
      ++n;
    return n;
  };
  std::size_t at = 0;
  std::set<std::string> grasps;
  for (const std::string& line : best_lines) {
    while (at < all_lines.size() && all_lines[at] != line) ++at;
    EXPECT_LT(at, all_lines.size()) << line << " is not among every path";
    EXPECT_TRUE(grasps.insert(last_ece(line)).second) << "two plans end at " << last_ece(line);
    for (const std::string& other : all_lines) {
      if (last_ece(other) == last_ece(line)) {
        EXPECT_LE(length(line), length(other)) << other;
      }
    }
  }
  std::set<std::string> all_grasps;
  for (const std::string& line : all_lines) all_grasps.insert(last_ece(line));
  EXPECT_EQ(grasps, all_grasps);
  EXPECT_FALSE(ecgrasp::io::ReadPlanFile(out + "/best.json").all_paths);
  EXPECT_TRUE(ecgrasp::io::ReadPlanFile(out + "/all.json").all_paths);

  // The same from the parameters file; a value that is not a boolean is named.
  const std::string params = out + "/params.json";
  std::ofstream(params) << R"({"search": {"all_paths": true}})";
  auto run = Plan(SceneDir() + " --params " + params);
  EXPECT_EQ(PlanSteps(run.output), all_lines) << run.output;
  std::ofstream(params) << R"({"search": {"all_paths": 1}})";
  run = Plan(SceneDir() + " --params " + params);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(params + ": search.all_paths"), std::string::npos) << run.output;
  // Ranked: each plan's score in plans.json, best first; a predicted success outside [0, 1]
  // is named.
  const ecgrasp::io::PlanFile ranked = ecgrasp::io::ReadPlanFile(out + "/best.json");
  for (std::size_t k = 1; k < ranked.plans.size(); ++k) {
    EXPECT_GE(ranked.plans[k - 1].score, ranked.plans[k].score);
  }
  EXPECT_GT(ranked.plans.front().score, 0.0);
  std::ofstream(params) << R"({"search": {"predicted_success_wall": 1.5}})";
  run = Plan(SceneDir() + " --params " + params);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(params + ": search.predicted_success_wall: must be in [0, 1]"),
            std::string::npos)
      << run.output;
}

TEST(EcgraspPlanAppTest, PrintParamsAndParamsFile) {
  auto run = Plan("--print-params");
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.output.find("\"smoothness_deg\""), std::string::npos);
  const std::string params = SceneDir() + "/params.json";
  std::ofstream(params) << R"({"eces": {"contact_force_N": 4.0}})";
  run = Plan(SceneDir() + " --params " + params);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ofstream(params) << R"({"eces": {"contact_force": 4.0}})";
  run = Plan(SceneDir() + " --params " + params);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(params + ": eces.contact_force: unknown parameter"), std::string::npos);
}

// A ROS camera_info YAML instead of camera.json (both layouts ROS writes), with the object
// given in the camera frame since the YAML has no pose.
TEST(EcgraspPlanAppTest, ReadsRosCameraInfoYaml) {
  const std::string dir = SceneDir();
  const auto camera =
      ecgrasp::io::ParseCameraFile(ecgrasp::io::ReadTextFile(dir + "/camera.json"), "camera.json");
  const auto object =
      ecgrasp::io::ParseObjectFile(ecgrasp::io::ReadTextFile(dir + "/object.json"), "object.json");
  ecgrasp::io::ObjectFile in_camera = object;
  in_camera.frame = "camera";
  in_camera.X_FO = camera.X_WC->inverse() * object.X_FO;
  std::ofstream(dir + "/object_camera.json") << ecgrasp::io::FormatObjectFile(in_camera);
  const auto& k = camera.intrinsics;
  const std::string matrix = std::to_string(k.fx) + ", 0, " + std::to_string(k.cx) + ", 0, " +
                             std::to_string(k.fy) + ", " + std::to_string(k.cy) + ", 0, 0, 1";
  std::ofstream(dir + "/calibration.yaml")
      << "image_width: 320\nimage_height: 240\ncamera_name: xtion\ncamera_matrix:\n  rows: 3\n"
         "  cols: 3\n  data: ["
      << matrix << "]\n";
  std::ofstream(dir + "/echo.yaml") << "height: 240\nwidth: 320\nK: [" << matrix << "]\n";
  for (const char* yaml : {"/calibration.yaml", "/echo.yaml"}) {
    const auto run = Plan("--depth " + dir + "/depth.png --camera " + dir + yaml + " --object " +
                          dir + "/object_camera.json");
    EXPECT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("frame: world from support plane under the object"),
              std::string::npos)
        << run.output;
  }
  std::ofstream(dir + "/short.yaml") << "height: 240\nwidth: 320\nK: [1, 2, 3]\n";
  const auto run = Plan("--depth " + dir + "/depth.png --camera " + dir + "/short.yaml --object " +
                        dir + "/object_camera.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find(dir + "/short.yaml: K: expected 9 numbers, got 3"), std::string::npos)
      << run.output;
}

// Copies the scene folder with one file replaced.
std::string Variant(const std::string& name, const std::string& file, const std::string& text) {
  const std::string dir = SceneDir() + "_bad_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::copy(SceneDir(), dir);
  if (!file.empty()) std::ofstream(dir + "/" + file) << text;
  return dir;
}

TEST(EcgraspPlanAppTest, BadInputsGiveOneLineNamingTheFileAndExit2) {
  struct Case {
    std::string dir;
    std::string expected;
  };
  const std::string camera = ecgrasp::io::ReadTextFile(SceneDir() + "/camera.json");
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  std::vector<Case> cases;
  {
    const std::string d = Variant("missing", "", "");
    std::filesystem::remove(d + "/depth.png");
    cases.push_back({d, d + "/depth.png: missing file or not an image"});
  }
  {
    // libpng would print "libpng error: ..." of its own through OpenCV: one line only here.
    const std::string d = Variant("truncated", "", "");
    const std::string png = ecgrasp::io::ReadTextFile(d + "/depth.png");
    std::ofstream(d + "/depth.png", std::ios::binary) << png.substr(0, png.size() / 2);
    cases.push_back({d, d + "/depth.png: corrupt or truncated PNG: "});
  }
  {
    const std::string d = Variant("text", "depth.png", "a depth image, honestly");
    cases.push_back({d, d + "/depth.png: not an image (a 16-bit PNG, or a 32-bit float TIFF"});
  }
  {
    const std::string d = Variant("eight_bit", "", "");
    ecgrasp::io::WritePng8(d + "/depth.png", {320, 240, std::vector<std::uint8_t>(320 * 240, 7)});
    cases.push_back({d, d + "/depth.png: expected 16-bit unsigned"});
  }
  {
    const std::string d = Variant("size", "", "");
    ecgrasp::io::WritePng16(d + "/depth.png",
                            {160, 120, std::vector<std::uint16_t>(160 * 120, 900)});
    cases.push_back({d, d + "/depth.png: image is 160x120 but"});
  }
  {
    const std::string d = Variant("all_invalid", "", "");
    ecgrasp::io::WritePng16(d + "/depth.png", {320, 240, std::vector<std::uint16_t>(320 * 240, 0)});
    cases.push_back({d, d + "/depth.png: every pixel is invalid"});
  }
  {
    const std::string d =
        Variant("fx", "camera.json", replaced(camera, "\"fx\": 285.2", "\"fx\": -285.2"));
    cases.push_back({d, d + "/camera.json: top level: fx must be in (0, 1e6] px"});
  }
  {
    const std::string d = Variant(
        "behind", "object.json",
        R"({"frame": "camera", "center": [0, 0, -1], "rotation_quat_wxyz": [1, 0, 0, 0], "extents_m": [0.1, 0.1, 0.1]})");
    cases.push_back({d, d + "/object.json: center: the object box is behind the camera"});
  }
  {
    const std::string d = Variant(
        "outside", "object.json",
        R"({"frame": "camera", "center": [5, 0, 1], "rotation_quat_wxyz": [1, 0, 0, 0], "extents_m": [0.1, 0.1, 0.1]})");
    cases.push_back({d, d + "/object.json: center: the object box projects outside the image"});
  }
  {
    const std::string d = Variant("badjson", "object.json", "{");
    cases.push_back({d, d + "/object.json: not valid JSON"});
  }
  {
    const std::string d = Variant("robot_no_translation", "robot_base.json",
                                  R"({"rotation_quat_wxyz": [1, 0, 0, 0]})");
    cases.push_back({d, d + "/robot_base.json: translation: missing"});
  }
  {
    // The robot's base is in the world frame: without the camera's pose it has no place.
    nlohmann::json no_pose = nlohmann::json::parse(camera);
    no_pose.erase("pose_world_camera");
    const std::string d = Variant("robot_no_camera_pose", "camera.json", no_pose.dump());
    std::ofstream(d + "/object.json")
        << R"({"frame": "camera", "center": [0, 0, 1], "rotation_quat_wxyz": [1, 0, 0, 0], "extents_m": [0.1, 0.1, 0.1]})";
    cases.push_back({d, d + "/robot_base.json: the robot's base is in the world frame, but the "
                            "camera's pose in it is not known (give pose_world_camera"});
  }
  for (const Case& c : cases) {
    const auto run = Plan(c.dir);
    EXPECT_EQ(run.exit_code, 2) << c.dir << "\n" << run.output;
    EXPECT_NE(run.output.find("ecgrasp-plan: " + c.expected), std::string::npos)
        << "expected: " << c.expected << "\ngot: " << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
  }
  EXPECT_EQ(Plan("").exit_code, 2);
  EXPECT_EQ(Plan(SceneDir() + " --bogus").exit_code, 2);
  EXPECT_EQ(Plan(SceneDir() + " --depth-scale abc").exit_code, 2);
  const auto bad_urdf = Plan(SceneDir() + " --urdf " + SceneDir() + "/none.urdf");
  EXPECT_EQ(bad_urdf.exit_code, 2);
  EXPECT_EQ(bad_urdf.output, "ecgrasp-plan: RobotModel: URDF file " + SceneDir() +
                                 "/none.urdf: cannot open text file (No such file or directory)\n");
  const auto urdf_alone = Plan(" --depth " + SceneDir() + "/depth.png --camera " + SceneDir() +
                               "/camera.json --object " + SceneDir() + "/object.json --urdf x");
  EXPECT_EQ(urdf_alone.exit_code, 2);
  EXPECT_NE(urdf_alone.output.find("--urdf goes with --robot-base"), std::string::npos)
      << urdf_alone.output;
}

}  // namespace

namespace hostile {

// A PNG of a claimed size with the given (zlib-compressed) 16-bit grey rows.
std::string PngBytes(unsigned width, unsigned height, const std::string& raw) {
  auto be32 = [](unsigned v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    unsigned crc = 0xFFFFFFFFu;  // CRC-32 of type and data, as PNG defines it
    for (const char c : body) {
      crc ^= static_cast<unsigned char>(c);
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return be32(static_cast<unsigned>(data.size())) + body + be32(~crc);
  };
  const std::string ihdr = be32(width) + be32(height) + std::string("\x10\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", raw) +
         chunk("IEND", "");
}

}  // namespace hostile

// The hostile inputs of the robustness issue, each a defect once (a crash, a hang, gigabytes of
// memory, a message without the file or on two lines): now every one exits 2 with one line that
// names the file, without running away. Time is bounded generously (a hang is what is tested,
// not speed); each case's wall time and peak RSS are printed (ctest -V) for the record.
TEST(EcgraspPlanAppTest, HostileInputsGiveOneLineNamingTheFileWithoutRunningAway) {
#if defined(__SANITIZE_ADDRESS__)
  const double limit_s = 60.0;
  const long limit_kb = 2L << 20;  // ASan's shadow memory and quarantine
#else
  const double limit_s = 10.0;
  const long limit_kb = 200L << 10;
#endif
  const std::string base = SceneDir();
  const std::string d = ecgrasp::test::ScratchDir() + "/hostile";
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  const std::string nested = std::string(100000, '[') + std::string(100000, ']');
  std::ofstream(d + "/nested.json") << nested;
  const std::string object = ecgrasp::io::ReadTextFile(base + "/object.json");
  auto with = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  std::ofstream(d + "/newline.json") << with(object, "\"world\"", "\"wor\\nld\"");
  std::ofstream(d + "/byte.json", std::ios::binary) << with(object, "\"world\"", "\"wor\xFFld\"");
  const std::string camera = ecgrasp::io::ReadTextFile(base + "/camera.json");
  std::ofstream(d + "/fx.json") << with(camera, "\"fx\": 285.2", "\"fx\": 1e400");
  std::ofstream(d + "/cx.json") << with(camera, "\"cx\": 159.5", "\"cx\": 1e300");
  {
    nlohmann::json far = nlohmann::json::parse(camera);
    far["pose_world_camera"]["translation"][0] = 1e308;
    std::ofstream(d + "/far.json") << far.dump();
  }
  std::ofstream(d + "/width.yaml") << "height: 240\nwidth: 99999999999\nK: [285.2, 0, 159.5, 0, "
                                      "285.2, 119.5, 0, 0, 1]\n";
  std::ofstream(d + "/smoothing.json") << R"({"perception": {"normal_smoothing_px_vga": 1e12}})";
  std::ofstream(d + "/smoothing300.json")
      << R"({"perception": {"normal_smoothing_px_vga": 1e300}})";
  std::ofstream(d + "/area.json") << R"({"eces": {"sliding_min_area_m2": -1}})";
  {
    std::ofstream(d + "/huge.json") << "{";
    std::filesystem::resize_file(d + "/huge.json", std::uintmax_t{100} << 20);  // sparse
  }
  std::filesystem::create_directories(d + "/dir.json");
  const std::string fifo = d + "/fifo.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // 20000 x 20000 claimed by a 100-byte PNG; a 0.5 MB zlib bomb of 16384 x 16384.
  std::ofstream(d + "/header.png", std::ios::binary)
      << hostile::PngBytes(20000, 20000, std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8));
  std::ofstream(d + "/bomb.png", std::ios::binary)
      << hostile::PngBytes(16384, 16384, ecgrasp::io::ReadTextFile(base + "/depth.png"));

  // PCDs: 4096 x 4096 points promised by 12 bytes; a compressed body claiming 4 GiB.
  const std::string pcd_header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4096\nHEIGHT "
      "4096\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 16777216\nDATA ";
  std::ofstream(d + "/claim.pcd", std::ios::binary) << pcd_header << "binary\n"
                                                    << std::string(12, '\0');
  // (16 x 16 points: 4096 x 4096 would be refused first, as the claim above.)
  std::string small_header = pcd_header;
  small_header.replace(small_header.find("WIDTH 4096"), 10, "WIDTH 16");
  small_header.replace(small_header.find("HEIGHT 4096"), 11, "HEIGHT 16");
  small_header.replace(small_header.find("POINTS 16777216"), 15, "POINTS 256");
  std::ofstream(d + "/lzf.pcd", std::ios::binary)
      << small_header << "binary_compressed\n"
      << std::string("\x04\x00\x00\x00\xf0\xff\xff\xff", 8) << "abcd";
  const std::string inputs = " --depth " + base + "/depth.png --camera " + base +
                             "/camera.json --object " + base + "/object.json";
  auto plan = [&](const std::string& depth, const std::string& camera_file,
                  const std::string& object_file, const std::string& extra = "") {
    return " --depth " + depth + " --camera " + camera_file + " --object " + object_file + " " +
           extra;
  };
  const std::string depth = base + "/depth.png", cam = base + "/camera.json",
                    obj = base + "/object.json";
  struct Case {
    std::string arguments;
    std::string expected;  // the one line starts "ecgrasp-plan: " and holds this
  };
  const std::string depth_limit = "not accepted: arrays and objects nested deeper than 64 levels";
  const std::vector<Case> cases = {
      {plan(depth, d + "/nested.json", obj), d + "/nested.json: " + depth_limit},
      {plan(depth, cam, d + "/nested.json"), d + "/nested.json: " + depth_limit},
      {inputs + " --params " + d + "/nested.json", d + "/nested.json: " + depth_limit},
      {inputs + " --hand-pose " + d + "/nested.json", d + "/nested.json: " + depth_limit},
      {plan(depth, "/dev/zero", obj), "/dev/zero: is not a regular file"},
      {inputs + " --params /dev/zero", "/dev/zero: is not a regular file"},
      {plan(depth, fifo, obj), fifo + ": is not a regular file"},
      {plan(depth, d + "/dir.json", obj), d + "/dir.json: is a directory"},
      {plan(depth, d + "/huge.json", obj), d + "/huge.json: 104857600 bytes, more than the 64 MiB"},
      {plan(depth, d + "/fx.json", obj), d + "/fx.json: not valid JSON"},
      // Camera problems are the camera file's (they were blamed on object.json).
      {plan(depth, d + "/cx.json", obj),
       d + "/cx.json: top level: cx must be within one image width of the image"},
      {plan(depth, d + "/far.json", obj),
       d + "/far.json: pose_world_camera.translation: expected coordinates within 1e4 m"},
      {plan(depth, cam, d + "/newline.json"),
       d + "/newline.json: frame: expected \"world\" or \"camera\", got \"wor\\nld\""},
      {plan(depth, cam, d + "/byte.json"), d + "/byte.json: not valid JSON"},
      {plan(depth, d + "/width.yaml", obj),
       d + "/width.yaml: width: expected an integer in [1, 8192], got \"99999999999\""},
      {inputs + " --params " + d + "/smoothing.json",
       "normal_smoothing_px_vga must be in (0, 200]"},
      {inputs + " --params " + d + "/smoothing300.json",
       "normal_smoothing_px_vga must be in (0, 200]"},
      {inputs + " --params " + d + "/area.json", "sliding_min_area_m2 must be in [0, 100]"},
      {plan(d + "/header.png", cam, obj), d + "/header.png: image is 20000x20000 but"},
      {plan(d + "/bomb.png", cam, obj), d + "/bomb.png: image is 16384x16384 but"},
      {inputs + " --depth-scale 0.001abc", "option --depth-scale: expected a number"},
      {" --cloud /dev/zero --object " + obj, "/dev/zero: is not a regular file"},
      {" --cloud " + d + "/claim.pcd --object " + obj,
       d + "/claim.pcd: truncated: the header promises 16777216 points"},
      {" --cloud " + d + "/lzf.pcd --object " + obj,
       d + "/lzf.pcd: the compressed body's sizes (4 compressed, 4294967280 uncompressed"},
  };
  for (const Case& c : cases) {
    const ecgrasp::test::MeasuredRun run =
        ecgrasp::test::RunAppMeasured("ecgrasp-plan", c.arguments, limit_s);
    SCOPED_TRACE(c.arguments.substr(0, 300));
    EXPECT_FALSE(run.timed_out);
    EXPECT_EQ(run.signal, 0);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_EQ(run.output.rfind("ecgrasp-plan: ", 0), 0u) << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos)
        << "expected: " << c.expected << "\ngot: " << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
    EXPECT_EQ(run.output.find('\xFF'), std::string::npos) << "a raw 0xFF byte echoed";
    EXPECT_LE(run.max_rss_kb, limit_kb) << run.output;
    std::cout << run.seconds << " s, " << run.max_rss_kb / 1024
              << " MB: " << run.output.substr(0, 100) << "\n";
  }
  std::filesystem::remove_all(d);
}

// A 32-bit float TIFF of the same depths (metres) gives the same plans as the 16-bit PNG: the
// TIFF path goes through OpenCV's imgcodecs, which the library loads only when it is needed.
// The plan lines of ecgrasp-plan's listing ("  1: 3 positioning -> ...").
std::string PlanLines(const std::string& output) {
  std::string lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  ", 0) == 0 && line.find(" -> ") != std::string::npos) lines += line + "\n";
  }
  return lines;
}

// The rendered depth image back-projected through the camera, as an ascii PCD written by hand
// (PCL's format, not PCL's writer; 9 digits, so floats come back exactly).
std::string AsciiPcdOf(const std::string& dir) {
  const ecgrasp::io::Image<std::uint16_t> png = ecgrasp::io::ReadPng16(dir + "/depth.png");
  const ecgrasp::core::CameraIntrinsics k =
      ecgrasp::io::ParseCameraFile(ecgrasp::io::ReadTextFile(dir + "/camera.json"), "camera")
          .intrinsics;
  std::string text =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n"
      "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
      std::to_string(png.width) + "\nHEIGHT " + std::to_string(png.height) +
      "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(png.width * png.height) +
      "\nDATA ascii\n";
  char line[96];
  for (int v = 0; v < png.height; ++v) {
    for (int u = 0; u < png.width; ++u) {
      const std::uint16_t d = png.data[static_cast<std::size_t>(v) * png.width + u];
      if (d == 0) {
        text += "nan nan nan\n";
        continue;
      }
      const float z = static_cast<float>(d * k.depth_scale);
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n",
                    static_cast<double>(static_cast<float>((u - k.cx) / k.fx * z)),
                    static_cast<double>(static_cast<float>((v - k.cy) / k.fy * z)),
                    static_cast<double>(z));
      text += line;
    }
  }
  return text;
}

TEST(EcgraspPlanAppTest, AFloatTiffGivesThePlansOfThePng) {
  const std::string dir = SceneDir();
  const ecgrasp::io::Image<std::uint16_t> png = ecgrasp::io::ReadPng16(dir + "/depth.png");
  const ecgrasp::io::CameraFile camera =
      ecgrasp::io::ParseCameraFile(ecgrasp::io::ReadTextFile(dir + "/camera.json"), "camera");
  cv::Mat metres(png.height, png.width, CV_32FC1);
  for (int v = 0; v < png.height; ++v) {
    for (int u = 0; u < png.width; ++u) {
      const std::uint16_t d = png.data[static_cast<std::size_t>(v) * png.width + u];
      metres.at<float>(v, u) = static_cast<float>(d * camera.intrinsics.depth_scale);
    }
  }
  const std::string tiff = dir + "_float.tiff";
  ASSERT_TRUE(cv::imwrite(tiff, metres));
  const auto from_png = Plan(dir);
  const auto from_tiff = Plan("--depth " + tiff + " --camera " + dir + "/camera.json --object " +
                              dir + "/object.json");
  ASSERT_EQ(from_tiff.exit_code, 0) << from_tiff.output;
  EXPECT_FALSE(PlanLines(from_png.output).empty()) << from_png.output;
  EXPECT_EQ(PlanLines(from_tiff.output), PlanLines(from_png.output));
}

// --cloud: the same frame as an organized PCD gives the depth image's plans, with the camera
// file's intrinsics or, without one (object box in the camera frame), intrinsics fitted to the
// points; the listing says which.
TEST(EcgraspPlanAppTest, AnOrganizedPcdGivesThePlansOfTheDepthImage) {
  const std::string dir = SceneDir();
  const std::string pcd = dir + "_cloud.pcd";
  std::ofstream(pcd) << AsciiPcdOf(dir);
  const auto from_png = Plan(dir);
  ASSERT_EQ(from_png.exit_code, 0) << from_png.output;
  ASSERT_FALSE(PlanLines(from_png.output).empty()) << from_png.output;
  const auto from_cloud =
      Plan("--cloud " + pcd + " --camera " + dir + "/camera.json --object " + dir + "/object.json");
  ASSERT_EQ(from_cloud.exit_code, 0) << from_cloud.output;
  EXPECT_NE(from_cloud.output.find("camera: 320x240, fx 285.20 fy 285.20 cx 159.50 cy 119.50 px, "
                                   "from " +
                                   dir + "/camera.json"),
            std::string::npos)
      << from_cloud.output;
  EXPECT_EQ(PlanLines(from_cloud.output), PlanLines(from_png.output));

  // No camera file: the box in the camera frame, the intrinsics fitted; the frame then comes
  // from the support plane (no camera pose), so only the fitted numbers are compared.
  const ecgrasp::io::CameraFile camera =
      ecgrasp::io::ParseCameraFile(ecgrasp::io::ReadTextFile(dir + "/camera.json"), "camera");
  ecgrasp::io::ObjectFile object =
      ecgrasp::io::ParseObjectFile(ecgrasp::io::ReadTextFile(dir + "/object.json"), "object");
  object.X_FO = camera.X_WC->inverse() * object.X_FO;
  object.frame = "camera";
  ecgrasp::io::WriteTextFile(dir + "_object_camera.json", ecgrasp::io::FormatObjectFile(object));
  const auto fitted = Plan("--cloud " + pcd + " --object " + dir + "_object_camera.json");
  ASSERT_EQ(fitted.exit_code, 0) << fitted.output;
  EXPECT_NE(fitted.output.find("camera: 320x240, fx 285.20 fy 285.20 cx 159.50 cy 119.50 px, "
                               "fitted to the cloud's points (no --camera)"),
            std::string::npos)
      << fitted.output;
  EXPECT_FALSE(PlanLines(fitted.output).empty()) << fitted.output;

  // Usage errors.
  for (const std::string& arguments :
       {"--cloud " + pcd + " --depth " + dir + "/depth.png --object " + dir + "/object.json",
        "--cloud " + pcd, dir + " --cloud " + pcd + " --object " + dir + "/object.json",
        "--cloud " + pcd + " --depth-scale 0.001 --object " + dir + "/object.json"}) {
    const auto run = Plan(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments << "\n" << run.output;
    EXPECT_NE(run.output.find("--cloud takes --object"), std::string::npos) << run.output;
  }
  // Without its PCD module (a broken install): one line naming the file and the module.
  ::setenv("ECGRASP_PCD_MODULE", "/nonexistent/libecgrasp_pcd.so", 1);
  const auto no_module =
      Plan("--cloud " + pcd + " --camera " + dir + "/camera.json --object " + dir + "/object.json");
  ::unsetenv("ECGRASP_PCD_MODULE");
  EXPECT_EQ(no_module.exit_code, 2);
  EXPECT_EQ(no_module.output.rfind(
                "ecgrasp-plan: " + pcd + ": reading PCD needs ecgrasp's PCD module", 0),
            0u)
      << no_module.output;
  EXPECT_NE(no_module.output.find("/nonexistent/libecgrasp_pcd.so"), std::string::npos);
  EXPECT_EQ(std::count(no_module.output.begin(), no_module.output.end(), '\n'), 1);
}

// The PCL perception backend is a module loaded on first use: it gives plans as the default
// backend does, and without it the run fails with one line saying what is missing.
TEST(EcgraspPlanAppTest, ThePclBackendIsLoadedWhenAsked) {
  const std::string dir = SceneDir();
  const std::string params = dir + "_pcl_backend.json";
  std::ofstream(params) << R"({"perception": {"backend": "pcl"}})";
  const auto pcl = Plan(dir + " --params " + params);
  ASSERT_EQ(pcl.exit_code, 0) << pcl.output;
  EXPECT_NE(pcl.output.find("wall_grasp"), std::string::npos) << pcl.output;
  ::setenv("ECGRASP_PCL_MODULE", "/nonexistent/libecgrasp_pcl.so", 1);
  const auto missing = Plan(dir + " --params " + params);
  const auto default_backend = Plan(dir);
  ::unsetenv("ECGRASP_PCL_MODULE");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.output.rfind("ecgrasp-plan: perception backend \"pcl\" needs ecgrasp's PCL "
                                 "module (libecgrasp_pcl.so",
                                 0),
            0u)
      << missing.output;
  EXPECT_EQ(std::count(missing.output.begin(), missing.output.end(), '\n'), 1) << missing.output;
  // The default backend never loads it.
  EXPECT_EQ(default_backend.exit_code, 0) << default_backend.output;
}

// FCL and OctoMap are a module too, loaded for the first collision check.
// OpenCV is a module loaded to draw the overlay (and for TIFF/EXR): planning from a PNG does
// not need it, and an overlay without it fails with one line naming what was tried.
TEST(EcgraspPlanAppTest, TheOpenCvModuleIsLoadedForTheOverlayOnly) {
  const std::string dir = SceneDir();
  ::setenv("ECGRASP_DRAW_MODULE", "/nonexistent/libecgrasp_draw.so", 1);
  const auto missing = Plan(dir + " --overlay " + dir + "_no_module.png");
  const auto plain = Plan(dir);
  ::unsetenv("ECGRASP_DRAW_MODULE");
  EXPECT_EQ(missing.exit_code, 2);
  const std::size_t last = missing.output.rfind('\n', missing.output.size() - 2);
  const std::string last_line = missing.output.substr(last == std::string::npos ? 0 : last + 1);
  EXPECT_EQ(last_line.rfind("ecgrasp-plan: drawing overlays and execution frames and reading TIFF "
                            "or EXR depth images need ecgrasp's OpenCV module",
                            0),
            0u)
      << missing.output;
  EXPECT_NE(last_line.find("/nonexistent/libecgrasp_draw.so"), std::string::npos) << last_line;
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_NE(plain.output.find("plans: "), std::string::npos);
}

// It is needed for --check-collisions and, with the robot known (SCENE_DIR/robot_base.json,
// --robot-base), for the default start pose; planning without either does not load it.
TEST(EcgraspPlanAppTest, TheCollisionModuleIsLoadedForTheCheckOnly) {
  const std::string dir = SceneDir();
  const std::string files = " --depth " + dir + "/depth.png --camera " + dir +
                            "/camera.json --object " + dir + "/object.json";
  ::setenv("ECGRASP_FCL_MODULE", "/nonexistent/libecgrasp_fcl.so", 1);
  const auto missing = Plan(files + " --check-collisions");
  const auto with_robot = Plan(dir);
  const auto unchecked = Plan(files);
  ::unsetenv("ECGRASP_FCL_MODULE");
  // The plan summary comes first; the check's failure is the last line.
  EXPECT_EQ(missing.exit_code, 2);
  const std::size_t last = missing.output.rfind('\n', missing.output.size() - 2);
  const std::string last_line = missing.output.substr(last == std::string::npos ? 0 : last + 1);
  EXPECT_EQ(last_line.rfind("ecgrasp-plan: collision checks need ecgrasp's FCL module", 0), 0u)
      << missing.output;
  EXPECT_NE(last_line.find("/nonexistent/libecgrasp_fcl.so"), std::string::npos) << last_line;
  EXPECT_EQ(with_robot.exit_code, 2);
  EXPECT_EQ(with_robot.output.rfind("ecgrasp-plan: collision checks need ecgrasp's FCL module", 0),
            0u)
      << with_robot.output;
  EXPECT_EQ(unchecked.exit_code, 0) << unchecked.output;
  EXPECT_EQ(unchecked.output.find("robot:"), std::string::npos) << unchecked.output;
  // The robot given explicitly, as SCENE_DIR/robot_base.json gives it.
  const auto explicit_robot = Plan(files + " --robot-base " + dir + "/robot_base.json");
  EXPECT_EQ(explicit_robot.exit_code, 0) << explicit_robot.output;
  EXPECT_NE(explicit_robot.output.find("robot: base at ("), std::string::npos)
      << explicit_robot.output;
  const auto from_dir = Plan(dir);
  EXPECT_NE(from_dir.output.find("robot: base at ("), std::string::npos) << from_dir.output;
}
