#include "ecgrasp/io/plan_file.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "json_reader.h"

namespace ecgrasp::io {
namespace {

using internal::Describe;
using internal::json;
using internal::ordered_json;
using internal::PoseFromJson;
using internal::PoseJson;
using internal::QuaternionJson;
using internal::Reader;
using internal::Vector3Json;
using internal::WrenchFromJson;
using internal::WrenchJson;

constexpr const char* kFormat = "ecgrasp.plans";
constexpr int kVersion = 1;

core::Obb ObbFromJson(const Reader& r, const json& j, const std::string& path) {
  const Eigen::Vector3d center =
      r.Vector<3>(r.Get(j, path, "center"), Reader::Join(path, "center"));
  const Eigen::Quaterniond q =
      r.Quaternion(r.Get(j, path, "rotation_quat_wxyz"), Reader::Join(path, "rotation_quat_wxyz"));
  const Eigen::Vector3d half =
      r.NonNegativeVector3(r.Get(j, path, "half_extents_m"), Reader::Join(path, "half_extents_m"));
  return core::Obb(center, q.toRotationMatrix(), half);
}

ordered_json ObbJson(const core::Obb& obb) {
  ordered_json j;
  j["center"] = Vector3Json(obb.center());
  j["rotation_quat_wxyz"] = QuaternionJson(obb.rotation());
  j["half_extents_m"] = Vector3Json(obb.half_extents());
  return j;
}

// The most rotations an orientation set given as "rotations" may list (each is compared with
// every cell of the grid).
constexpr std::size_t kMaxRotationsPerSet = 4608;

// An orientation set's optional "cell_count" must be the file's grid's: a set written on
// another grid would silently mean other orientations.
void CheckCellCount(const Reader& r, const json& j, const std::string& path, int level) {
  if (const json* count = r.Find(j, path, "cell_count")) {
    const int cells = r.Integer(*count, Reader::Join(path, "cell_count"));
    if (cells != core::So3Grid::CellCount(level)) {
      r.Fail(Reader::Join(path, "cell_count"),
             "set is on a " + std::to_string(cells) + "-cell grid but the file uses " +
                 std::to_string(core::So3Grid::CellCount(level)) + " cells");
    }
  }
}

// The one key of an orientation set that says how it is given; more than one or none is an
// error (which one to believe would be a guess).
const char* OrientationSpec(const Reader& r, const json& j, const std::string& path) {
  static const char* const kSpecs[] = {"all",       "approach_within", "about_axis",
                                       "rotations", "cells",           "ranges"};
  const char* spec = nullptr;
  for (const char* key : kSpecs) {
    if (j.contains(key)) {
      if (spec != nullptr) {
        r.Fail(path, std::string("give only one of \"") + spec + "\" and \"" + key + "\"");
      }
      spec = key;
    }
  }
  if (spec == nullptr) {
    r.Fail(path,
           "expected one of \"all\", \"approach_within\", \"about_axis\", \"rotations\", "
           "\"cells\", \"ranges\"");
  }
  return spec;
}

// An orientation set given as "rotations": the cells within a tolerance of any listed rotation.
core::OrientationSet RotationsFromJson(const Reader& r, const json& value, const std::string& field,
                                       int level) {
  const std::string list_path = Reader::Join(field, "quats_wxyz");
  const json& list = r.Array(r.Get(value, field, "quats_wxyz"), list_path);
  // Each rotation is compared with every cell: their number is bounded (a set of more
  // orientations is written as "cells" or "ranges").
  if (list.size() > kMaxRotationsPerSet) {
    r.Fail(list_path, "at most " + std::to_string(kMaxRotationsPerSet) + " rotations, got " +
                          std::to_string(list.size()) + " (give \"cells\" or \"ranges\")");
  }
  std::vector<Eigen::Quaterniond> rotations;
  for (size_t i = 0; i < list.size(); ++i) {
    rotations.push_back(r.Quaternion(list[i], Reader::Index(list_path, i)));
  }
  return core::OrientationSet::FromRotations(rotations, r.Tolerance(value, field), level);
}

// A cell index of a grid of `cell_count` cells, checked to be on it.
int CellFromJson(const Reader& r, const json& c, const std::string& cell_path, int cell_count) {
  const int index = r.Integer(c, cell_path);
  if (index < 0 || index >= cell_count) {
    r.Fail(cell_path, "cell " + std::to_string(index) + " out of range [0, " +
                          std::to_string(cell_count) + ")");
  }
  return index;
}

// An orientation set given as "cells" (a list of cell indices) or, if `ranges`, as "ranges"
// (a list of inclusive [first, last] runs of cells).
core::OrientationSet CellsFromJson(const Reader& r, const json& value, const std::string& field,
                                   int level, bool ranges) {
  core::OrientationSet set(level);
  const int n = set.cell_count();
  const json& list = r.Array(value, field);
  // Ranges marked in a difference array and inserted once: O(ranges + cells) however much
  // they overlap (200 000 overlapping ranges took 32 s inserted one by one).
  std::vector<int> starts(static_cast<size_t>(n) + 1, 0);
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string item = Reader::Index(field, i);
    if (!ranges) {
      set.Insert(CellFromJson(r, list[i], item, n));
      continue;
    }
    if (!list[i].is_array() || list[i].size() != 2) {
      r.Fail(item, "expected a [first, last] pair, got " + Describe(list[i]));
    }
    const int first = CellFromJson(r, list[i][0], Reader::Index(item, 0), n);
    const int last = CellFromJson(r, list[i][1], Reader::Index(item, 1), n);
    if (last < first) r.Fail(item, "last cell is before the first");
    ++starts[static_cast<size_t>(first)];
    --starts[static_cast<size_t>(last) + 1];
  }
  int open = 0;
  for (int c = 0; c < n; ++c) {
    open += starts[static_cast<size_t>(c)];
    if (open > 0) set.Insert(c);
  }
  return set;
}

// Orientation sets: exactly one of "all", "approach_within", "about_axis", "rotations",
// "cells", "ranges" (inclusive [first, last] runs), optionally with "cell_count" to check.
core::OrientationSet OrientationsFromJson(const Reader& r, const json& j, const std::string& path,
                                          int level) {
  r.ExpectObject(j, path);
  CheckCellCount(r, j, path, level);
  const char* spec = OrientationSpec(r, j, path);
  const std::string field = Reader::Join(path, spec);
  const json& value = j.at(spec);
  const std::string s(spec);
  if (s == "all") {
    return r.Boolean(value, field) ? core::OrientationSet::All(level)
                                   : core::OrientationSet::None(level);
  }
  if (s == "approach_within") {
    return core::OrientationSet::ApproachWithin(
        r.Direction(r.Get(value, field, "direction"), Reader::Join(field, "direction")),
        r.Tolerance(value, field), level);
  }
  if (s == "about_axis") {
    const Eigen::Quaterniond q0 = r.Quaternion(r.Get(value, field, "rotation_quat_wxyz"),
                                               Reader::Join(field, "rotation_quat_wxyz"));
    return core::OrientationSet::AboutAxis(
        q0.toRotationMatrix(),
        r.Direction(r.Get(value, field, "axis"), Reader::Join(field, "axis")),
        r.Tolerance(value, field), level);
  }
  if (s == "rotations") return RotationsFromJson(r, value, field, level);
  return CellsFromJson(r, value, field, level, s == "ranges");
}

ordered_json OrientationsJson(const core::OrientationSet& set) {
  ordered_json ranges = ordered_json::array();
  const std::vector<int> cells = set.Cells();
  for (size_t i = 0; i < cells.size();) {
    size_t k = i;
    while (k + 1 < cells.size() && cells[k + 1] == cells[k] + 1) ++k;
    ranges.push_back({cells[i], cells[k]});
    i = k + 1;
  }
  ordered_json j;
  j["cell_count"] = set.cell_count();
  j["count"] = cells.size();
  j["ranges"] = std::move(ranges);
  return j;
}

core::ContactModes ModesFromJson(const Reader& r, const json& j, const std::string& path) {
  r.Array(j, path);
  core::ContactModes modes;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string item = Reader::Index(path, i);
    const std::string name = r.String(j[i], item);
    try {
      modes = modes.Or(core::ContactModes{core::ContactModeFromString(name)});
    } catch (const std::invalid_argument& e) {
      r.Fail(item, e.what());
    }
  }
  if (modes.Empty()) r.Fail(path, "expected at least one of away, caged, grasped");
  return modes;
}

ordered_json ModesJson(core::ContactModes modes) {
  ordered_json j = ordered_json::array();
  for (core::ContactMode m : modes.Modes()) j.push_back(std::string(core::ToString(m)));
  return j;
}

ece::EceKind KindFromJson(const Reader& r, const json& j, const std::string& path) {
  try {
    return ece::EceKindFromString(r.String(j, path));
  } catch (const std::invalid_argument& e) {
    r.Fail(path, e.what());
  }
}

ece::Ece EceFromJson(const Reader& r, const json& j, const std::string& path, int level) {
  ece::Ece e;
  e.id = r.Integer(r.Get(j, path, "id"), Reader::Join(path, "id"));
  e.kind = KindFromJson(r, r.Get(j, path, "kind"), Reader::Join(path, "kind"));
  e.obb = ObbFromJson(r, r.Get(j, path, "obb"), Reader::Join(path, "obb"));
  e.orientations = OrientationsFromJson(r, r.Get(j, path, "orientations"),
                                        Reader::Join(path, "orientations"), level);
  e.wrench = WrenchFromJson(r, r.Get(j, path, "wrench"), Reader::Join(path, "wrench"));
  e.modes = ModesFromJson(r, r.Get(j, path, "modes"), Reader::Join(path, "modes"));
  return e;
}

ordered_json EceJson(const ece::Ece& e) {
  ordered_json j;
  j["id"] = e.id;
  j["kind"] = std::string(ece::ToString(e.kind));
  j["obb"] = ObbJson(e.obb);
  j["orientations"] = OrientationsJson(e.orientations);
  j["wrench"] = WrenchJson(e.wrench);
  j["modes"] = ModesJson(e.modes);
  return j;
}

int KnownId(const Reader& r, const std::set<int>& ids, const json& j, const std::string& path) {
  const int id = r.Integer(j, path);
  if (ids.count(id) == 0) r.Fail(path, "no ECE has id " + std::to_string(id));
  return id;
}

// The top-level fields before "eces": the format and version this reader accepts, the frame,
// the grid the ECEs' orientation sets are on, the poses, and where gravity came from.
void ReadHeader(const Reader& r, const json& root, PlanFile* file) {
  if (const json* format = r.Find(root, "", "format")) {
    if (r.String(*format, "format") != kFormat) {
      r.Fail("format", std::string("expected \"") + kFormat + "\", got " + Describe(*format));
    }
  }
  if (const json* version = r.Find(root, "", "version")) {
    if (r.Integer(*version, "version") != kVersion) {
      r.Fail("version", "this ecgrasp reads version " + std::to_string(kVersion));
    }
  }
  if (const json* frame = r.Find(root, "", "frame")) {
    file->frame = r.String(*frame, "frame");
    if (file->frame != "world" && file->frame != "camera") {
      r.Fail("frame", "expected \"world\" or \"camera\", got \"" + file->frame + "\"");
    }
  }
  if (const json* cells = r.Find(root, "", "so3_cells")) {
    try {
      file->so3_level = core::So3Grid::LevelForCellCount(r.Integer(*cells, "so3_cells"));
    } catch (const std::invalid_argument& e) {
      r.Fail("so3_cells", e.what());
    }
  }
  if (const json* pose = r.Find(root, "", "hand_pose")) {
    file->hand_pose = PoseFromJson(r, *pose, "hand_pose");
  }
  if (const json* pose = r.Find(root, "", "pose_world_camera")) {
    file->pose_world_camera = PoseFromJson(r, *pose, "pose_world_camera");
  }
  if (const json* source = r.Find(root, "", "gravity_source")) {
    file->gravity_source = r.String(*source, "gravity_source");
  }
}

// The ECEs (their orientation sets on the grid of file->so3_level, so after ReadHeader), and
// their ids: what the graph and the plans may refer to. An id may be given once only.
std::set<int> ReadEces(const Reader& r, const json& root, PlanFile* file) {
  const json& eces = r.Array(r.Get(root, "", "eces"), "eces");
  std::set<int> ids;
  for (size_t i = 0; i < eces.size(); ++i) {
    const std::string path = Reader::Index("eces", i);
    file->eces.push_back(EceFromJson(r, eces[i], path, file->so3_level));
    if (!ids.insert(file->eces.back().id).second) {
      r.Fail(path + ".id", "duplicate ECE id " + std::to_string(file->eces.back().id));
    }
  }
  return ids;
}

// The "graph" object: its edges, start and goals, each naming ECEs by an id in `ids`.
void ReadGraph(const Reader& r, const std::set<int>& ids, const json& graph, PlanFile* file) {
  file->has_graph = true;
  const json& edges = r.Array(r.Get(graph, "graph", "edges"), "graph.edges");
  for (size_t i = 0; i < edges.size(); ++i) {
    const std::string path = Reader::Index("graph.edges", i);
    if (!edges[i].is_array() || edges[i].size() != 2) {
      r.Fail(path, "expected a [from_id, to_id] pair, got " + Describe(edges[i]));
    }
    const int from = KnownId(r, ids, edges[i][0], Reader::Index(path, 0));
    const int to = KnownId(r, ids, edges[i][1], Reader::Index(path, 1));
    file->edges.emplace_back(from, to);
  }
  const json& start = r.Get(graph, "graph", "start");
  if (!start.is_null()) file->start_id = KnownId(r, ids, start, "graph.start");
  const json& goals = r.Array(r.Get(graph, "graph", "goals"), "graph.goals");
  for (size_t i = 0; i < goals.size(); ++i) {
    file->goal_ids.push_back(KnownId(r, ids, goals[i], Reader::Index("graph.goals", i)));
  }
}

// One plan at `path`: a non-empty sequence of known ECE ids, its grasp kind and its score.
planning::Plan PlanFromJson(const Reader& r, const std::set<int>& ids, const json& p,
                            const std::string& path) {
  planning::Plan plan;
  const std::string ids_path = path + ".ece_ids";
  const json& list = r.Array(r.Get(p, path, "ece_ids"), ids_path);
  if (list.empty()) r.Fail(ids_path, "a plan needs at least one ECE");
  for (size_t k = 0; k < list.size(); ++k) {
    plan.ece_ids.push_back(KnownId(r, ids, list[k], Reader::Index(ids_path, k)));
  }
  plan.grasp_kind = KindFromJson(r, r.Get(p, path, "grasp_kind"), path + ".grasp_kind");
  if (const json* score = r.Find(p, path, "score")) plan.score = r.Number(*score, path + ".score");
  return plan;
}

// A plan's "collision_check" object at path cp: whether the grasp is collision free, in which
// grasp orientation, and what the hand hit otherwise.
PlanCollisionCheck CollisionCheckFromJson(const Reader& r, const json& check,
                                          const std::string& cp) {
  PlanCollisionCheck c;
  c.free = r.Boolean(r.Get(check, cp, "free"), cp + ".free");
  c.grasp_orientation = r.Integer(r.Get(check, cp, "grasp_orientation"), cp + ".grasp_orientation");
  if (c.grasp_orientation < 0) r.Fail(cp + ".grasp_orientation", "expected >= 0");
  c.hit = r.String(r.Get(check, cp, "hit"), cp + ".hit");
  return c;
}

// The "plans" array, with their collision checks: every plan has one or none does, so that
// collision_checks[i] is plans[i]'s.
void ReadPlans(const Reader& r, const std::set<int>& ids, const json& plans, PlanFile* file) {
  file->has_plans = true;
  r.Array(plans, "plans");
  for (size_t i = 0; i < plans.size(); ++i) {
    const std::string path = Reader::Index("plans", i);
    const json& p = plans[i];
    file->plans.push_back(PlanFromJson(r, ids, p, path));
    const json* check = r.Find(p, path, "collision_check");
    if (i > 0 && (check != nullptr) != !file->collision_checks.empty()) {
      r.Fail(path, "collision_check: every plan has one or none does");
    }
    if (check != nullptr) {
      file->collision_checks.push_back(
          CollisionCheckFromJson(r, *check, path + ".collision_check"));
    }
  }
}

// The "search" object: which limits the plan search hit, and why it found no plan if so.
void ReadSearch(const Reader& r, const json& search, PlanFile* file) {
  if (const json* v = r.Find(search, "search", "length_limit_hit")) {
    file->length_limit_hit = r.Boolean(*v, "search.length_limit_hit");
  }
  if (const json* v = r.Find(search, "search", "count_limit_hit")) {
    file->count_limit_hit = r.Boolean(*v, "search.count_limit_hit");
  }
  if (const json* v = r.Find(search, "search", "expansion_limit_hit")) {
    file->expansion_limit_hit = r.Boolean(*v, "search.expansion_limit_hit");
  }
  if (const json* v = r.Find(search, "search", "all_paths")) {
    file->all_paths = r.Boolean(*v, "search.all_paths");
  }
  if (const json* v = r.Find(search, "search", "no_plan_reason")) {
    file->no_plan_reason = r.String(*v, "search.no_plan_reason");
  }
}

}  // namespace

PlanFile ParsePlanFile(const std::string& json_text, const std::string& source_name) {
  const Reader r(source_name);
  const json root = internal::ParseObject(r, json_text, source_name);
  PlanFile file;
  ReadHeader(r, root, &file);
  const std::set<int> ids = ReadEces(r, root, &file);
  if (const json* graph = r.Find(root, "", "graph")) ReadGraph(r, ids, *graph, &file);
  if (const json* plans = r.Find(root, "", "plans")) ReadPlans(r, ids, *plans, &file);
  if (const json* search = r.Find(root, "", "search")) ReadSearch(r, *search, &file);
  if (const json* timings = r.Find(root, "", "timings_s")) {
    r.ExpectObject(*timings, "timings_s");
    for (const auto& [stage, seconds] : timings->items()) {
      file.timings_s[stage] = r.Number(seconds, "timings_s." + stage);
    }
  }
  return file;
}

PlanFile ReadBack(const PlanFile& file) {
  return ParsePlanFile(FormatPlanFile(file), "plans.json (read back)");
}

std::string FormatPlanFile(const PlanFile& file) {
  ordered_json root;
  root["format"] = kFormat;
  root["version"] = kVersion;
  root["frame"] = file.frame;
  root["so3_cells"] = core::So3Grid::CellCount(file.so3_level);
  if (file.hand_pose) root["hand_pose"] = PoseJson(*file.hand_pose);
  if (file.pose_world_camera) root["pose_world_camera"] = PoseJson(*file.pose_world_camera);
  if (!file.gravity_source.empty()) root["gravity_source"] = file.gravity_source;
  root["eces"] = ordered_json::array();
  for (const ece::Ece& e : file.eces) root["eces"].push_back(EceJson(e));
  if (file.has_graph) {
    ordered_json graph;
    graph["edges"] = ordered_json::array();
    for (const auto& [from, to] : file.edges) graph["edges"].push_back({from, to});
    graph["start"] = file.start_id ? ordered_json(*file.start_id) : ordered_json(nullptr);
    graph["goals"] = file.goal_ids;
    root["graph"] = std::move(graph);
  }
  if (file.has_plans) {
    root["plans"] = ordered_json::array();
    const bool checked = file.collision_checks.size() == file.plans.size();
    for (std::size_t i = 0; i < file.plans.size(); ++i) {
      const planning::Plan& plan = file.plans[i];
      ordered_json p;
      p["ece_ids"] = plan.ece_ids;
      p["grasp_kind"] = std::string(ece::ToString(plan.grasp_kind));
      p["score"] = plan.score;
      if (checked) {
        const PlanCollisionCheck& c = file.collision_checks[i];
        ordered_json check;
        check["free"] = c.free;
        check["grasp_orientation"] = c.grasp_orientation;
        check["hit"] = c.hit;
        p["collision_check"] = std::move(check);
      }
      root["plans"].push_back(std::move(p));
    }
    ordered_json search;
    search["length_limit_hit"] = file.length_limit_hit;
    search["count_limit_hit"] = file.count_limit_hit;
    search["expansion_limit_hit"] = file.expansion_limit_hit;
    search["all_paths"] = file.all_paths;
    search["no_plan_reason"] = file.no_plan_reason;
    root["search"] = std::move(search);
  }
  if (!file.timings_s.empty()) {
    ordered_json timings = ordered_json::object();
    for (const auto& [stage, seconds] : file.timings_s) timings[stage] = seconds;
    root["timings_s"] = std::move(timings);
  }
  return root.dump(2) + "\n";
}

PlanFile ReadPlanFile(const std::string& path) { return ParsePlanFile(ReadTextFile(path), path); }

void WritePlanFile(const PlanFile& file, const std::string& path) {
  WriteTextFile(path, FormatPlanFile(file));
}

void SetGraph(const planning::EceGraph& graph, std::optional<int> start_vertex, PlanFile* file) {
  file->has_graph = true;
  file->edges.clear();
  for (int v = 0; v < graph.num_vertices(); ++v) {
    for (int w : graph.successors(v)) file->edges.emplace_back(graph.ece(v).id, graph.ece(w).id);
  }
  file->start_id.reset();
  if (start_vertex) file->start_id = graph.ece(*start_vertex).id;
  file->goal_ids.clear();
  for (int v : graph.Goals()) file->goal_ids.push_back(graph.ece(v).id);
}

void SetPlans(const planning::PlanSearchResult& search, PlanFile* file) {
  file->has_plans = true;
  file->plans = search.plans;
  file->length_limit_hit = search.length_limit_hit;
  file->count_limit_hit = search.count_limit_hit;
  file->expansion_limit_hit = search.expansion_limit_hit;
  file->all_paths = search.all_paths;
  file->no_plan_reason = search.reason;
}

Eigen::Isometry3d ParsePose(const std::string& json_text, const std::string& source_name) {
  const Reader r(source_name);
  return PoseFromJson(r, internal::ParseObject(r, json_text, source_name), "");
}

Eigen::Isometry3d ReadPoseFile(const std::string& path) {
  return ParsePose(ReadTextFile(path), path);
}

std::string FormatPoseFile(const Eigen::Isometry3d& X) { return PoseJson(X).dump(2) + "\n"; }

}  // namespace ecgrasp::io
