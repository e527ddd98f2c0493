#pragma once
// Drawing the map and roadmap layers shared by `taws roadmap --svg` and `taws plan --svg`.
#include <cstdint>
#include <vector>

#include "taws/map/OccupancyGrid.h"
#include "taws/report/Svg.h"
#include "taws/roadmap/Roadmap.h"

namespace taws {

// A canvas covering the map, scaled so that the longer side is about `target_px`.
Svg make_map_canvas(const OccupancyGrid& grid, double target_px = 1200.0);
// Occupied cells dark, unknown light grey, the inflation margin (cells blocked
// in `inflated` but free in the map) pale.
void draw_map(Svg& svg, const OccupancyGrid& grid, const std::vector<std::uint8_t>* inflated);
// Edges thin blue, nodes dots, the start a green disc (2-D roadmaps; higher
// dimensions are drawn by their first two coordinates).
void draw_roadmap(Svg& svg, const Roadmap& roadmap, double edge_opacity = 0.5);

}  // namespace taws
