#include "taws/report/MapDrawing.h"

#include <algorithm>

#include "taws/map/BoxDecomposition.h"

namespace taws {

namespace {
void draw_boxes(Svg& svg, const OccupancyGrid& grid, const std::vector<std::uint8_t>& mask, const std::string& fill,
                double opacity) {
  for (const CellBox& b : merge_cells_into_boxes(mask, grid.width(), grid.height())) {
    std::vector<std::pair<double, double>> pts(4);
    const double gx[4] = {double(b.x0), double(b.x1), double(b.x1), double(b.x0)};
    const double gy[4] = {double(b.y0), double(b.y0), double(b.y1), double(b.y1)};
    for (int k = 0; k < 4; ++k) grid.grid_to_world(gx[k], gy[k], pts[k].first, pts[k].second);
    svg.polygon(pts, fill, opacity);
  }
}
}  // namespace

Svg make_map_canvas(const OccupancyGrid& grid, double target_px) {
  double lo[2], hi[2];
  grid.world_bounds(lo, hi);
  const double longest = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  return Svg(lo[0], lo[1], hi[0], hi[1], target_px / std::max(longest, 1e-9));
}

void draw_map(Svg& svg, const OccupancyGrid& grid, const std::vector<std::uint8_t>* inflated) {
  svg.begin_group("map");
  std::vector<std::uint8_t> unknown(grid.cell_count()), occupied(grid.cell_count());
  for (std::size_t i = 0; i < grid.cell_count(); ++i) {
    unknown[i] = grid.states()[i] == CellState::unknown;
    occupied[i] = grid.states()[i] == CellState::occupied;
  }
  draw_boxes(svg, grid, unknown, "#c8c8c8", 1.0);
  if (inflated) {
    std::vector<std::uint8_t> margin(grid.cell_count());
    for (std::size_t i = 0; i < grid.cell_count(); ++i)
      margin[i] = (*inflated)[i] && grid.states()[i] == CellState::free;
    draw_boxes(svg, grid, margin, "#f0d8d8", 1.0);
  }
  draw_boxes(svg, grid, occupied, "#303030", 1.0);
  svg.end_group();
}

void draw_roadmap(Svg& svg, const Roadmap& r, double edge_opacity) {
  if (r.size() == 0) return;
  const bool planar = r.dimension() >= 2;
  const auto y = [&](NodeId i) { return planar ? r.coord(i, 1) : 0.0; };
  svg.begin_group("roadmap");
  for (const Edge& e : r.edges())
    svg.line(r.coord(e.a, 0), y(e.a), r.coord(e.b, 0), y(e.b), "#3060c0", 0.8, edge_opacity);
  for (NodeId i = 0; i < r.size(); ++i) svg.circle(r.coord(i, 0), y(i), 1.6, "#1a3a80");
  svg.circle(r.coord(r.start(), 0), y(r.start()), 5.0, "#20a040", "white", 1.0);
  svg.end_group();
}

}  // namespace taws
