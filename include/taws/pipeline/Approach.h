#pragma once
// The approaches a run may take, behind one entry point shared by `taws plan`,
// `taws bench` and the Python and ROS faces: TAWS (the anytime loop), the
// paper's two baselines FWPG and PPRM, and the reference (the whole-roadmap
// optimum, the optimality-gap yardstick).
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "taws/anytime/AnytimeLoop.h"
#include "taws/anytime/Baselines.h"
#include "taws/pipeline/Workspace.h"

namespace taws {

enum class Approach { taws, fwpg, pprm, reference };
const char* to_string(Approach approach);
std::optional<Approach> parse_approach(std::string_view text);  // "taws" | "fwpg" | "pprm" | "reference"
// Every approach, in the order reports list them.
std::span<const Approach> all_approaches();

// Runs `approach` over the workspace with its options (anytime, sampler) and
// `planner`. `stop` is joined to the workspace's own (a plugin call over its
// limit stops the run); an external request ends it early with the best plan so far.
AnytimeResult run_approach(Approach approach, const Workspace& workspace, Planner& planner, const StopToken& stop = {},
                           const AnytimeHooks& hooks = {});

// The planner the workspace's options ask for, naming PDDL objects as the workspace does.
std::unique_ptr<Planner> make_planner(const Workspace& workspace);

}  // namespace taws
