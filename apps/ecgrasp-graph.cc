// ecgrasp-graph: an ECE set file → the transition graph, every plan to a grasp, plans.json,
// a Graphviz graph, and (with --explain / --why) the transition terms that keep pairs apart.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli.h"
#include "ecgrasp/io/graphviz.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/planning/planner.h"

namespace {

using ecgrasp::ece::EceKind;

std::string CountByKind(const std::map<EceKind, int>& counts) {
  std::ostringstream out;
  bool first = true;
  for (EceKind kind : ecgrasp::ece::kAllEceKinds) {
    const auto it = counts.find(kind);
    if (it == counts.end()) continue;
    out << (first ? "" : ", ") << ecgrasp::ece::ToString(kind) << " " << it->second;
    first = false;
  }
  return out.str();
}

std::pair<int, int> ParsePair(const std::string& text) {
  const size_t comma = text.find(',');
  try {
    if (comma == std::string::npos) throw std::invalid_argument("");
    size_t used_a = 0;
    size_t used_b = 0;
    const int a = std::stoi(text.substr(0, comma), &used_a);
    const int b = std::stoi(text.substr(comma + 1), &used_b);
    if (used_a != comma || used_b != text.size() - comma - 1) throw std::invalid_argument("");
    return {a, b};
  } catch (const std::exception&) {
    throw std::invalid_argument("option --why: expected two ECE ids as I,J, got \"" + text + "\"");
  }
}

// The command line: usage, description, every option and the epilog --help prints.
ecgrasp::cli::ArgParser MakeArgParser() {
  ecgrasp::cli::ArgParser args(
      "ecgrasp-graph ECE_FILE [options]",
      "Builds the transition graph of a set of environmental-constraint exploitations (ECEs)\n"
      "with the five-term rule of Eppner & Brock 2015, Sec. III, finds the start ECE that\n"
      "contains the current hand pose, and prints plans from it to a grasp: one per goal,\n"
      "its path with the fewest ECEs (--all-paths: every simple path).\n"
      "ECE_FILE is an ECE set or plans.json file (format \"ecgrasp.plans\", see README.md).",
      "Exit status: 0 on success (also when no plan exists: the summary says why),\n"
      "2 on bad arguments or a bad input file.\n\n"
      "Example:\n"
      "  ecgrasp-graph data/eces/banana.json --out plans.json --graph graph.dot --why 0,3");
  args.AddOption("--hand-pose", "FILE",
                 "current hand pose {\"translation\",\"rotation_quat_wxyz\"} in the file's frame "
                 "(default: the file's \"hand_pose\")");
  args.AddOption("--out", "FILE", "write plans.json: ECEs, graph, plans, timings");
  args.AddOption("--graph", "FILE", "write the graph as Graphviz DOT (render: dot -Tpng)");
  args.AddFlag("--explain",
               "list every ordered pair of ECEs that is not connected, with the "
               "failing transition terms");
  args.AddOption("--why", "I,J", "explain the pair of ECE ids I -> J (repeatable)", true);
  args.AddOption("--max-length", "N", "longest plan, in ECEs, 1..64 (default 12)");
  args.AddOption("--max-plans", "N", "most plans returned, 1..1000000 (default 10000)");
  args.AddFlag("--all-paths",
               "every simple path to every goal (the paper's enumeration), not one plan per goal "
               "(its fewest ECEs, then the lowest ids)");
  return args;
}

ecgrasp::planning::PlannerOptions ReadPlannerOptions(const ecgrasp::cli::ArgParser& args) {
  ecgrasp::planning::PlannerOptions options;
  options.search.max_plan_length = args.GetInt("--max-length", 12, 1, 64);
  options.search.max_plans = args.GetInt("--max-plans", 10000, 1, 1000000);
  options.search.all_paths = args.Has("--all-paths");
  return options;
}

// The input, the graph, the start and the plans found, one line each, and a note for every
// limit the search reached (its plans are then not all there are).
void PrintSummary(const std::string& path, const ecgrasp::io::PlanFile& file,
                  const ecgrasp::planning::PlannerResult& result,
                  const ecgrasp::planning::PlannerOptions& options) {
  const ecgrasp::planning::EceGraph& graph = result.graph;
  std::map<EceKind, int> ece_counts;
  for (const auto& e : file.eces) ++ece_counts[e.kind];
  std::cout << "ECE set: " << path << " (" << file.frame << " frame, "
            << ecgrasp::core::So3Grid::CellCount(file.so3_level) << "-cell SO(3) grid)\n";
  std::cout << "ECEs: " << graph.num_vertices() << " (" << CountByKind(ece_counts) << ")\n";
  std::cout << "graph: " << graph.num_vertices() << " vertices, " << graph.num_edges() << " edges, "
            << graph.Goals().size() << " goals, start: ";
  if (result.start_vertex) {
    const auto& start = graph.ece(*result.start_vertex);
    std::cout << "ECE " << start.id << " (" << ecgrasp::ece::ToString(start.kind) << ")\n";
  } else {
    std::cout << "none (" << result.start_reason << ")\n";
  }
  std::map<EceKind, int> plan_counts;
  for (const auto& plan : result.search.plans) ++plan_counts[plan.grasp_kind];
  std::cout << "plans: " << result.search.plans.size();
  if (!result.search.plans.empty()) {
    std::cout << " (" << CountByKind(plan_counts) << ")"
              << (options.search.all_paths ? ", every path"
                                           : ", one per goal (--all-paths for every path)");
  }
  if (!result.search.reason.empty()) std::cout << " — " << result.search.reason;
  std::cout << "\n";
  if (result.search.length_limit_hit) {
    std::cout << "  note: paths longer than " << options.search.max_plan_length
              << " ECEs were not explored (--max-length)\n";
  }
  if (result.search.count_limit_hit) {
    std::cout << "  note: more than " << options.search.max_plans
              << " plans exist; only the first were kept (--max-plans)\n";
  }
  if (result.search.expansion_limit_hit) {
    std::cout << "  note: the search stopped after " << options.search.max_expansions
              << " steps (search.max_expansions); more plans may exist\n";
  }
}

// One line per plan, numbered from 1: its ECEs from the start to the grasp.
void PrintPlans(const ecgrasp::planning::PlannerResult& result) {
  const ecgrasp::planning::EceGraph& graph = result.graph;
  for (size_t k = 0; k < result.search.plans.size(); ++k) {
    const auto& plan = result.search.plans[k];
    std::cout << "  " << k + 1 << ":";
    for (size_t i = 0; i < plan.ece_ids.size(); ++i) {
      const auto& e = graph.ece(*graph.VertexOfId(plan.ece_ids[i]));
      std::cout << (i == 0 ? " " : " -> ") << e.id << " " << ecgrasp::ece::ToString(e.kind);
    }
    std::cout << "\n";
  }
}

// One line for the ordered pair of vertices from_v -> to_v: connected, or the transition terms
// that fail.
void ExplainPair(const ecgrasp::planning::EceGraph& graph, int from_v, int to_v) {
  const auto& from = graph.ece(from_v);
  const auto& to = graph.ece(to_v);
  const auto terms = graph.rule().Explain(from, to);
  std::cout << "  " << from.id << " " << ecgrasp::ece::ToString(from.kind) << " -> " << to.id << " "
            << ecgrasp::ece::ToString(to.kind) << ": "
            << (terms.holds() ? "connected" : "not connected: " + terms.DescribeFailures()) << "\n";
}

// --why: each pair of ECE ids explained, in the order given. An id the set does not have is
// printed to stderr and false returned, so that the caller exits 2 without writing any file;
// the pairs before it have been explained.
bool PrintWhy(const ecgrasp::planning::EceGraph& graph, const std::vector<std::pair<int, int>>& why,
              const std::string& path) {
  std::cout << "why:\n";
  for (const auto& [a, b] : why) {
    const auto va = graph.VertexOfId(a);
    const auto vb = graph.VertexOfId(b);
    if (!va || !vb) {
      std::cerr << "ecgrasp-graph: --why " << a << "," << b << ": " << path
                << " has no ECE with id " << (!va ? a : b) << "\n";
      return false;
    }
    ExplainPair(graph, *va, *vb);
  }
  return true;
}

// --explain: every ordered pair of distinct ECEs without an edge.
void PrintUnconnectedPairs(const ecgrasp::planning::EceGraph& graph) {
  std::cout << "not connected:\n";
  for (int i = 0; i < graph.num_vertices(); ++i) {
    for (int j = 0; j < graph.num_vertices(); ++j) {
      if (i != j && !graph.HasEdge(i, j)) ExplainPair(graph, i, j);
    }
  }
}

// The files asked for (--out, --graph), each announced once written. plans.json is the input
// file with the graph, the plans and their timings added.
void WriteOutputs(const ecgrasp::cli::ArgParser& args,
                  const ecgrasp::planning::PlannerResult& result, ecgrasp::io::PlanFile* file) {
  if (args.Has("--out")) {
    file->timings_s["graph"] = result.graph_time_s;
    file->timings_s["plans"] = result.search_time_s;
    ecgrasp::io::SetGraph(result.graph, result.start_vertex, file);
    ecgrasp::io::SetPlans(result.search, file);
    ecgrasp::io::WritePlanFile(*file, args.Get("--out"));
    std::cout << "wrote " << args.Get("--out") << "\n";
  }
  if (args.Has("--graph")) {
    const std::string dot_path = args.Get("--graph");
    std::ofstream dot(dot_path);
    if (!dot) throw std::runtime_error(dot_path + ": cannot open file for writing");
    ecgrasp::io::WriteGraphviz(dot, result.graph, result.start_vertex, result.search.plans);
    dot.close();
    if (!dot) throw std::runtime_error(dot_path + ": write error");
    std::cout << "wrote " << dot_path << "\n";
  }
}

int Run(int argc, const char* const* argv) {
  ecgrasp::cli::ArgParser args = MakeArgParser();
  if (const auto code = args.ParseOrExitCode("ecgrasp-graph", argc, argv)) return *code;
  if (args.positionals().size() != 1) {
    std::cerr << "ecgrasp-graph: expected exactly one ECE_FILE (see --help)\n";
    return 2;
  }
  const std::string path = args.positionals()[0];
  const ecgrasp::planning::PlannerOptions options = ReadPlannerOptions(args);
  std::vector<std::pair<int, int>> why;
  for (const std::string& pair : args.GetAll("--why")) why.push_back(ParsePair(pair));

  ecgrasp::io::PlanFile file = ecgrasp::io::ReadPlanFile(path);
  if (args.Has("--hand-pose")) file.hand_pose = ecgrasp::io::ReadPoseFile(args.Get("--hand-pose"));
  const ecgrasp::planning::PlannerResult result =
      ecgrasp::planning::PlanGrasps(file.eces, file.hand_pose, options);

  PrintSummary(path, file, result, options);
  PrintPlans(result);
  std::printf("timings: graph %.3f ms, start + plans %.3f ms\n", 1e3 * result.graph_time_s,
              1e3 * result.search_time_s);
  if (!why.empty() && !PrintWhy(result.graph, why, path)) return 2;
  if (args.Has("--explain")) PrintUnconnectedPairs(result.graph);
  WriteOutputs(args, result, &file);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return ecgrasp::cli::Main("ecgrasp-graph", argc, argv, Run); }
