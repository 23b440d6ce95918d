#include "ecgrasp/scene/scene.h"

#include <gtest/gtest.h>

namespace ecgrasp::scene {
namespace {

const std::string kScenes = std::string(ECGRASP_DATA_DIR) + "/scenes/";

// A box on a table: the object's bottom at the table top z = 0.72.
const std::string kOnTable =
    R"({"translation": [0.5, 0, 0.74], "rotation_quat_wxyz": [1, 0, 0, 0]})";

std::string SceneText(const std::string& object_pose = kOnTable, const std::string& extra = "") {
  return R"({"format": "ecgrasp.scene", "version": 1, "name": "t", "seed": 3,
    "primitives": [
      {"name": "table", "label": "table", "type": "box",
       "pose": {"translation": [0.5, 0, 0.70], "rotation_quat_wxyz": [1, 0, 0, 0]},
       "extents_m": [0.8, 1.0, 0.04]},
      {"name": "can", "label": "clutter", "type": "cylinder",
       "pose": {"translation": [0.2, 0.3, 0.78], "rotation_quat_wxyz": [1, 0, 0, 0]},
       "radius_m": 0.03, "length_m": 0.12},
      {"name": "floor", "label": "floor", "type": "plane",
       "pose": {"translation": [0, 0, 0], "rotation_quat_wxyz": [1, 0, 0, 0]}})" +
         extra + R"(],
    "object": {"pose": )" +
         object_pose + R"(, "extents_m": [0.2, 0.04, 0.04], "mass_kg": 0.12},
    "camera": {"width": 320, "height": 240, "fx": 285, "fy": 285, "cx": 159.5, "cy": 119.5,
               "pose_world_camera": {"translation": [0, 0, 1.5], "rotation_quat_wxyz": [0, 1, 0, 0]}},
    "sensor": {"baseline_m": 0.05, "dropout_probability": 0.01}})";
}

TEST(SceneTest, ParsesAndRoundTrips) {
  const Scene scene = ParseScene(SceneText(), "t.json");
  ASSERT_EQ(scene.primitives.size(), 3u);
  EXPECT_EQ(scene.primitives[1].type, PrimitiveType::kCylinder);
  EXPECT_EQ(scene.primitives[1].radius_m, 0.03);
  EXPECT_EQ(scene.sensor.baseline_m, 0.05);
  EXPECT_EQ(scene.sensor.dropout_probability, 0.01);
  EXPECT_TRUE(scene.sensor.axial_noise) << "defaults for fields not given";
  EXPECT_EQ(scene.seed, 3u);
  const std::string text = FormatScene(scene);
  EXPECT_EQ(FormatScene(ParseScene(text, "again.json")), text);
}

TEST(SceneTest, EveryShippedSceneLoadsAndIsStable) {
  for (const char* name :
       {"banana", "table_open", "table_wall", "wall_120", "table_edge", "shelf"}) {
    const Scene scene = ReadSceneFile(kScenes + name + "/scene.json");
    EXPECT_EQ(CheckStaticStability(scene), "") << name;
    EXPECT_EQ(scene.name, name);
  }
}

TEST(SceneTest, UnstableObjectsAreRejected) {
  // Floating 5 cm above the table.
  EXPECT_THROW(ParseScene(SceneText(R"({"translation": [0.5, 0, 0.79],
                                        "rotation_quat_wxyz": [1, 0, 0, 0]})"),
                          "t.json"),
               std::runtime_error);
  // Centre of mass beyond the table's edge (x = 0.9 + 0.05).
  try {
    ParseScene(SceneText(R"({"translation": [0.95, 0, 0.74], "rotation_quat_wxyz": [1, 0, 0, 0]})"),
               "t.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("t.json: object: not statically stable"),
              std::string::npos)
        << e.what();
  }
  // Tilted by 10° about x: no horizontal face.
  EXPECT_THROW(ParseScene(SceneText(R"({"translation": [0.5, 0, 0.745],
                                        "rotation_quat_wxyz": [0.9962, 0.0872, 0, 0]})"),
                          "t.json"),
               std::runtime_error);
  // Resting on the table but through the can.
  EXPECT_THROW(ParseScene(SceneText(R"({"translation": [0.25, 0.3, 0.74],
                                        "rotation_quat_wxyz": [1, 0, 0, 0]})"),
                          "t.json"),
               std::runtime_error);
  // Standing on its end (rotated 90° about y) is stable too.
  EXPECT_NO_THROW(ParseScene(SceneText(R"({"translation": [0.5, 0, 0.82],
                                           "rotation_quat_wxyz": [0.7071068, 0, 0.7071068, 0]})"),
                             "t.json"));
}

TEST(SceneTest, BadFilesNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{", "bad.json: not valid JSON"},
      {R"({"primitives": []})", "bad.json: object: missing"},
      {SceneText(kOnTable, R"(, {"name": "table", "type": "box", "pose": {"translation": [0, 0, 0],
          "rotation_quat_wxyz": [1, 0, 0, 0]}, "extents_m": [1, 1, 1]})"),
       "bad.json: primitives[3].name: duplicate primitive name \"table\""},
      {SceneText(kOnTable, R"(, {"name": "x", "type": "cone", "pose": {"translation": [0, 0, 0],
          "rotation_quat_wxyz": [1, 0, 0, 0]}})"),
       "bad.json: primitives[3].type: expected \"box\", \"cylinder\" or \"plane\""},
      {SceneText(kOnTable, R"(, {"name": "x", "type": "box", "pose": {"translation": [0, 0, 0],
          "rotation_quat_wxyz": [1, 0, 0, 0]}, "extents_m": [1, -1, 1]})"),
       "bad.json: primitives[3].extents_m[1]: expected a number > 0"},
      {SceneText(kOnTable, R"(, {"name": "x", "type": "cylinder", "pose": {"translation": [0, 0, 0],
          "rotation_quat_wxyz": [1, 0, 0, 0]}, "radius_m": 0.1})"),
       "bad.json: primitives[3].length_m: missing"},
  };
  for (const auto& [text, message] : cases) {
    try {
      ParseScene(text, "bad.json");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u)
          << "got: " << e.what() << "\nexpected: " << message;
    }
  }
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::string good = SceneText();
  const std::vector<std::pair<std::string, std::string>> field_cases = {
      {replaced(good, "\"fx\": 285", "\"fx\": -285"),
       "bad.json: camera: fx must be in (0, 1e6] px"},
      {replaced(good, "\"width\": 320", "\"width\": 0"), "bad.json: camera: width and height"},
      {replaced(good, "\"dropout_probability\": 0.01", "\"dropout_probability\": 1.5"),
       "bad.json: sensor: dropout_probability"},
      {replaced(good, "\"mass_kg\": 0.12", "\"mass_kg\": 0"),
       "bad.json: object.mass_kg: expected a number > 0"},
      {replaced(good, "\"seed\": 3", "\"seed\": -3"), "bad.json: seed: expected an integer >= 0"},
  };
  for (const auto& [text, message] : field_cases) {
    try {
      ParseScene(text, "bad.json");
      ADD_FAILURE() << "no error for: " << message;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u)
          << "got: " << e.what() << "\nexpected: " << message;
    }
  }
  EXPECT_THROW(ReadSceneFile("/nonexistent/scene.json"), std::runtime_error);
}

}  // namespace
}  // namespace ecgrasp::scene
