#pragma once
// The taws C++ API in one include: typed run options, the pipeline that
// builds a run stage by stage (Workspace), the approaches (TAWS, FWPG, PPRM,
// the reference), the stop token, reports, and scenario files for those who
// have one. Link taws::engine (find_package(taws)).
//
//   taws::RunOptions run;                 // map, robot, roadmap, plugins, task, ...
//   const taws::Workspace ws(run, stop);  // roadmap, costs, scores, task
//   auto planner = taws::make_planner(ws);
//   taws::AnytimeResult r = taws::run_approach(taws::Approach::taws, ws, *planner, stop);
#include "taws/anytime/AnytimeLoop.h"
#include "taws/anytime/Baselines.h"
#include "taws/anytime/TaskSpace.h"
#include "taws/core/StopToken.h"
#include "taws/core/Value.h"
#include "taws/pipeline/Approach.h"
#include "taws/pipeline/RunOptions.h"
#include "taws/pipeline/Workspace.h"
#include "taws/planners/PlannerFactory.h"
#include "taws/report/PlanReport.h"
#include "taws/roadmap/RoadmapIO.h"
#include "taws/scenario/Scenario.h"
#include "taws/version.h"
