// ECE sets and plans.json (io::ParsePlanFile); a file that parses gets its graph built and its
// plans searched, as ecgrasp-graph does. Also hybrid automata (io::ParseAutomaton).
#include "ecgrasp/io/automaton_file.h"
#include "ecgrasp/io/plan_file.h"
#include "ecgrasp/planning/planner.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = ecgrasp::fuzz::Text(data, size);
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors([&] {
    const ecgrasp::io::PlanFile file = ecgrasp::io::ParsePlanFile(text, "plans.json");
    ecgrasp::planning::PlannerOptions options;
    options.search.max_expansions = 100000;  // the search's bound is tested elsewhere
    ecgrasp::planning::PlanGrasps(file.eces, file.hand_pose, options);
  });
  ecgrasp::fuzz::ExpectOnlyDocumentedErrors(
      [&] { ecgrasp::io::ParseAutomaton(text, "automaton.json"); });
  return 0;
}
