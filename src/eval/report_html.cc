// index.html of ecgrasp-eval: the paper's Section V beside our numbers, charts as inline SVG,
// every scene with its overlay.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "ecgrasp/eval/evaluate.h"

namespace ecgrasp::eval {
namespace {

constexpr ece::EceKind kKinds[] = {ece::EceKind::kEdgeGrasp, ece::EceKind::kSurfaceGrasp,
                                   ece::EceKind::kWallGrasp};
const char* const kKindNames[] = {"edge", "surface", "wall"};
// Eppner & Brock 2015, Sec. V: 30 scenes, 218 plans, final grasps 64 % edge, 27 % surface,
// 9 % wall, 62 % of the plans judged feasible by inspection.
constexpr double kPaperShare[] = {0.64, 0.27, 0.09};

std::string Escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Number(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

std::string Share(int part, int whole) {
  return whole > 0 ? Number(100.0 * part / whole, 0) + " %" : "–";
}

// Horizontal bars, one group per label, one bar per series: values in [0, max].
struct Series {
  std::string name;
  std::string colour;
  std::vector<double> values;
  std::vector<std::string> texts;
};

std::string BarChart(const std::string& title, const std::vector<std::string>& labels,
                     const std::vector<Series>& series, double max) {
  const int bar = 14, gap = 10, left = 120, width = 360;
  const int group = bar * static_cast<int>(series.size()) + gap;
  const int height = 30 + group * static_cast<int>(labels.size()) + 20;
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << left + width + 140 << "' height='"
      << height << "' font-family='sans-serif' font-size='12'>\n<text x='0' y='16' "
      << "font-weight='bold'>" << Escape(title) << "</text>\n";
  for (std::size_t l = 0; l < labels.size(); ++l) {
    const int y0 = 30 + static_cast<int>(l) * group;
    svg << "<text x='0' y='" << y0 + bar << "'>" << Escape(labels[l]) << "</text>\n";
    for (std::size_t s = 0; s < series.size(); ++s) {
      const double v = series[s].values[l];
      const int w = max > 0 ? static_cast<int>(width * std::clamp(v / max, 0.0, 1.0)) : 0;
      const int y = y0 + static_cast<int>(s) * bar;
      svg << "<rect x='" << left << "' y='" << y << "' width='" << w << "' height='" << bar - 2
          << "' fill='" << series[s].colour << "'><title>" << Escape(series[s].name) << "</title>"
          << "</rect><text x='" << left + w + 4 << "' y='" << y + bar - 3 << "'>"
          << Escape(series[s].name + ": " + series[s].texts[l]) << "</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace

std::string FormatReportHtml(const std::vector<SceneResult>& results,
                             const std::vector<std::string>& overlays) {
  const Totals all = Summarize(results);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>ecgrasp-eval"
          "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:70em}"
          "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
          "padding:3px 8px;text-align:left;vertical-align:top}th{background:#eee}"
          ".real{color:#080}.not{color:#b00}img{max-width:32em}</style></head><body>\n"
          "<h1>ecgrasp-eval</h1>\n<p>Every plan's final grasp judged against the renderer's "
          "ground truth: <b>real</b> when it uses a true feature the object can be pushed to "
          "(README, ecgrasp-eval)";
  if (all.simulated > 0) html << "; every plan also executed on the simulated WAM + BH-262";
  html << ".</p>\n";

  // The paper's Section V beside ours.
  html << "<h2>Paper and ecgrasp</h2>\n<table><tr><th></th><th>Eppner &amp; Brock 2015, "
          "Sec. V</th><th>ecgrasp</th></tr>\n";
  html << "<tr><td>scenes</td><td>30</td><td>" << all.scenes << "</td></tr>\n";
  html << "<tr><td>plans (per scene)</td><td>218 (3.6)</td><td>" << all.plans << " ("
       << Number(all.scenes > 0 ? static_cast<double>(all.plans) / all.scenes : 0.0, 1)
       << ")</td></tr>\n";
  html << "<tr><td>scenes with a plan</td><td>30 of 30</td><td>" << all.scenes_with_plan << " of "
       << all.scenes << "</td></tr>\n";
  html << "<tr><td>final grasps: edge / surface / wall</td><td>64 / 27 / 9 %</td><td>";
  for (std::size_t k = 0; k < 3; ++k) {
    html << (k ? " / " : "") << Share(CountOf(all.plans_by_kind, kKinds[k]), all.plans);
  }
  html << "</td></tr>\n<tr><td>plans feasible</td><td>62 % (judged by inspection)</td><td>"
       << Share(all.real, all.plans) << " real (judged by ground truth)</td></tr>\n";
  html << "<tr><td>edge grasps on shadow edges</td><td>most of the infeasible plans</td><td>"
       << all.shadow_edges << "</td></tr>\n";
  html << "<tr><td>plans succeeding in execution</td><td>not measured (\"we executed some of "
          "them on a real robotic platform\", Fig. 9)</td><td>"
       << (all.simulated > 0 ? Share(all.successes, all.simulated) + " in simulation"
                             : std::string("not simulated (--sim)"))
       << "</td></tr>\n";
  if (all.ranked_scenes > 0) {
    html << "<tr><td>top-ranked plan succeeding</td><td>plans not ranked</td><td>"
         << all.top_ranked_successes << " of " << all.ranked_scenes << " scenes ("
         << Share(all.top_ranked_successes, all.ranked_scenes)
         << "); a random plan: " << Number(100.0 * all.random_plan_successes / all.ranked_scenes, 0)
         << " %</td></tr>\n";
  }
  if (all.perturbed_runs > 0) {
    html << "<tr><td>runs succeeding with the object's pose perturbed</td><td>not "
            "measured</td><td>"
         << all.perturbed_successes << " of " << all.perturbed_runs << " ("
         << Share(all.perturbed_successes, all.perturbed_runs) << "); " << all.robust_plans
         << " of " << all.perturbed_plans << " plans succeeded in every run</td></tr>\n";
  }
  html << "</table>\n";

  // Charts.
  std::vector<std::string> labels(std::begin(kKindNames), std::end(kKindNames));
  Series paper{"paper", "#999", {}, {}};
  Series ours{"ecgrasp", "#3465a4", {}, {}};
  for (std::size_t k = 0; k < 3; ++k) {
    paper.values.push_back(kPaperShare[k]);
    paper.texts.push_back(Number(100.0 * kPaperShare[k], 0) + " %");
    const int n = CountOf(all.plans_by_kind, kKinds[k]);
    ours.values.push_back(all.plans > 0 ? static_cast<double>(n) / all.plans : 0.0);
    ours.texts.push_back(Share(n, all.plans));
  }
  html << BarChart("Final grasps by kind", labels, {paper, ours}, 1.0);
  Series real{"real", "#4e9a06", {}, {}};
  Series success{"succeeded in simulation", "#3465a4", {}, {}};
  for (std::size_t k = 0; k < 3; ++k) {
    const int n = CountOf(all.plans_by_kind, kKinds[k]);
    const int r = CountOf(all.real_by_kind, kKinds[k]);
    real.values.push_back(n > 0 ? static_cast<double>(r) / n : 0.0);
    real.texts.push_back(std::to_string(r) + "/" + std::to_string(n));
    const int run = CountOf(all.simulated_by_kind, kKinds[k]);
    const int ok = CountOf(all.success_by_kind, kKinds[k]);
    success.values.push_back(run > 0 ? static_cast<double>(ok) / run : 0.0);
    success.texts.push_back(std::to_string(ok) + "/" + std::to_string(run));
  }
  std::vector<Series> per_kind{real};
  if (all.simulated > 0) per_kind.push_back(success);
  html << BarChart("Share real, and succeeding in simulation, per grasp kind", labels, per_kind,
                   1.0);
  std::vector<std::string> names;
  Series plan_time{"planning", "#3465a4", {}, {}};
  Series sim_time{"simulation", "#f08a24", {}, {}};
  double longest = 0.0;
  for (const SceneResult& r : results) {
    names.push_back(r.name);
    plan_time.values.push_back(r.plan_time_s);
    plan_time.texts.push_back(Number(1e3 * r.plan_time_s, 0) + " ms");
    sim_time.values.push_back(r.sim_time_s);
    sim_time.texts.push_back(Number(r.sim_time_s, 1) + " s");
    longest = std::max({longest, r.plan_time_s, r.sim_time_s});
  }
  std::vector<Series> times{plan_time};
  if (all.simulated > 0) times.push_back(sim_time);
  html << BarChart("Time per scene (wall clock)", names, times, longest);

  // Totals per kind of scene.
  std::vector<std::string> kinds = SceneKinds(results);
  kinds.push_back("");  // all
  html << "<h2>Totals</h2>\n<table><tr><th>scenes</th><th>with a plan</th><th>plans</th>";
  for (const char* k : kKindNames) html << "<th>" << k << ": real</th>";
  html << "<th>all real</th>";
  if (all.simulated > 0) {
    for (const char* k : kKindNames) html << "<th>" << k << ": succeeded</th>";
    html << "<th>all succeeded</th>";
  }
  html << "</tr>\n";
  for (const std::string& kind : kinds) {
    const Totals t = Summarize(results, kind);
    html << "<tr><td>" << Escape(kind.empty() ? "all" : kind) << ": " << t.scenes << "</td><td>"
         << t.scenes_with_plan << "</td><td>" << t.plans << "</td>";
    for (const ece::EceKind k : kKinds) {
      html << "<td>" << CountOf(t.real_by_kind, k) << "/" << CountOf(t.plans_by_kind, k) << "</td>";
    }
    html << "<td>" << t.real << "/" << t.plans << " (" << Share(t.real, t.plans) << ")</td>";
    if (all.simulated > 0) {
      for (const ece::EceKind k : kKinds) {
        html << "<td>" << CountOf(t.success_by_kind, k) << "/" << CountOf(t.simulated_by_kind, k)
             << "</td>";
      }
      html << "<td>" << t.successes << "/" << t.simulated << " (" << Share(t.successes, t.simulated)
           << ")</td>";
    }
    html << "</tr>\n";
  }
  html << "</table>\n";

  // Every scene.
  html << "<h2>Scenes</h2>\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const SceneResult& r = results[i];
    html << "<h3 id='" << Escape(r.name) << "'>" << Escape(r.name) << "</h3>\n";
    if (i < overlays.size() && !overlays[i].empty()) {
      html << "<a href='" << Escape(overlays[i]) << "'><img src='" << Escape(overlays[i])
           << "' alt='overlay of " << Escape(r.name) << "'></a>\n";
    }
    if (r.plans.empty()) {
      html << "<p>No plan: " << Escape(r.no_plan_reason) << "</p>\n";
      continue;
    }
    html << "<table><tr><th>plan</th><th>final grasp</th><th>judged</th>"
         << (r.simulated ? "<th>simulated</th>" : "") << "</tr>\n";
    for (const PlanVerdict& v : r.plans) {
      html << "<tr><td>" << v.plan << "</td><td>" << ece::ToString(v.grasp_kind) << " (ECE "
           << v.grasp_ece << ")</td><td class='" << (v.real ? "real" : "not") << "'>"
           << (v.real ? "real: " : "not real: ") << Escape(v.reason) << "</td>";
      if (r.simulated) {
        html << "<td class='" << (v.outcome == "success" ? "real" : "not") << "'>"
             << Escape(v.outcome)
             << (v.outcome == "success"
                     ? ""
                     : " in '" + Escape(v.failed_mode) + "': " + Escape(v.sim_reason))
             << "</td>";
      }
      html << "</tr>\n";
    }
    html << "</table>\n";
  }
  html << "</body></html>\n";
  return html.str();
}

}  // namespace ecgrasp::eval
