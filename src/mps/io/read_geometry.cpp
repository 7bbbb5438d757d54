#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/core/error.hpp"
#include "mps/io/case_sections.hpp"

namespace mps::io {

void read_geometry(TableReader g, Case& c) {
  auto fluid = g.tables("fluid");
  if (fluid.empty()) g.problem("fluid", "missing: a case needs at least one [[geometry.fluid]] block");
  for (auto& f : fluid) {
    f.choice<int>("type", "rectangle", {{"rectangle", 0}});
    FluidRectangle block{f.point("min", std::nullopt), f.point("max", std::nullopt),
                         f.boolean("clip_to_walls", false)};
    if ((block.upper.array() <= block.lower.array()).any())
      f.problem("max", "must be greater than min in every component");
    f.finish();
    c.geometry.fluid.push_back(block);
  }
  std::set<std::string> wall_names;
  auto walls = g.tables("wall");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    auto& w = walls[k];
    WallSurface<2> surface;
    surface.key = fmt::format("geometry.wall[{}]", k);
    if (w.has("name")) {
      surface.name = w.text("name", std::nullopt);
      if (!valid_name(surface.name))
        w.problem("name", "use letters, digits, '_', '-' and '.' only");
      else if (!wall_names.insert(surface.name).second)
        w.problem("name", fmt::format("\"{}\" is used by another wall", surface.name));
    }
    enum class Shape { box, polyline };
    const Shape shape =
        w.choice<Shape>("type", std::nullopt, {{"box", Shape::box}, {"polyline", Shape::polyline}});
    const int wall_layers = static_cast<int>(w.integer("wall_layers", 1, between(1, 10)));
    const int dummy_layers = static_cast<int>(w.integer("dummy_layers", 2, between(0, 10)));
    WallPolyline line;
    if (shape == Shape::box) {
      const Vec<2> lower = w.point("min", std::nullopt), upper = w.point("max", std::nullopt);
      if ((upper.array() <= lower.array()).any())
        w.problem("max", "must be greater than min in every component");
      line = box_wall(lower, upper, w.boolean("open_top", true), wall_layers, dummy_layers);
    } else {
      line.points = w.points("points", 2);
      line.closed = w.boolean("closed", false);
      line.solid_on_right = w.choice<bool>("solid_side", "right", {{"right", true}, {"left", false}});
      line.wall_layers = wall_layers;
      line.dummy_layers = dummy_layers;
      for (std::size_t v = 0; v + 1 < line.points.size(); ++v)
        if (!((line.points[v + 1] - line.points[v]).norm() > 0)) {
          w.problem("points", fmt::format("points {} and {} coincide", v, v + 1));
          break;
        }
    }
    w.finish();
    surface.points = line.points;
    surface.closed = line.closed;
    surface.solid_on_right = line.solid_on_right;
    c.run.walls.push_back(std::move(surface));
    c.geometry.walls.push_back(line);
  }
  g.finish();
}

}  // namespace mps::io
