#pragma once
// What `taws plan` reports: the JSON object on stdout (status, metrics,
// solutions, phases, the plan with routes), the plan in POPF text form, and
// the picture (the paper's Figure 2: map, score heat map, roadmap, sampled
// waypoints, the activities they enable, the route).
#include <nlohmann/json.hpp>
#include <string>

#include "taws/anytime/AnytimeLoop.h"
#include "taws/pipeline/Workspace.h"

namespace taws {

// Metres travelled by a solution's goto legs (roadmap path lengths).
double plan_distance(const Workspace& ws, const Solution& s);

// The plan as a list of steps {start, duration, action, from, to, route, waypoint, activity, x, y}.
nlohmann::json plan_steps_json(const Workspace& ws, const Solution& s);

// The whole stdout object for a finished run.
nlohmann::json run_json(const Workspace& ws, const AnytimeResult& r, const std::string& mode);

// POPF / OPTIC text: "0.000: (goto_waypoint kenny wp0 wp3)  [2.310]", one action per line.
std::string plan_popf_text(const Workspace& ws, const Solution& s);

// SVG of the run (best solution drawn when there is one).
std::string plan_svg(const Workspace& ws, const AnytimeResult& r);

}  // namespace taws
