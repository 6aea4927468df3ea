#include "app/io/slope_data.hpp"

#include "app/io/error.hpp"

namespace runout::io {

std::string wall_kind(const profiles::WallIds& ids, int k) {
  if (k == ids.terrain) return "terrain";
  if (k == ids.left_end) return "left_end";
  if (k == ids.right_end) return "right_end";
  return "wall";
}

SlopeData slope_data(const profiles::PackedSlope& slope, SlopeProvenance provenance) {
  SlopeData s;
  const core::Particles& p = slope.particles;
  const std::size_t n = p.size();
  s.id.resize(n);
  s.x.resize(n);
  s.y.resize(n);
  s.radius.resize(n);
  s.zone.resize(n);
  s.grid_column.resize(n);
  s.grid_row.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.id[i] = p.id[i];
    s.x[i] = p.x[i];
    s.y[i] = p.y[i];
    s.radius[i] = p.radius[i];
    s.zone[i] = i < slope.zone.size() ? slope.zone[i] : 0;
    s.grid_column[i] = i < slope.grid_column.size() ? slope.grid_column[i] : 0;
    s.grid_row[i] = i < slope.grid_row.size() ? slope.grid_row[i] : 0;
  }
  s.wall_x = slope.walls.vx;
  s.wall_y = slope.walls.vy;
  s.first_vertex = slope.walls.first_vertex;
  for (int k = 0; k < slope.walls.polyline_count(); ++k)
    s.wall_kind.push_back(wall_kind(slope.wall_ids, k));
  s.ground_x = slope.ground.x;
  s.ground_y = slope.ground.z;
  provenance.x_begin_m = slope.body.x_begin_m;
  provenance.x_end_m = slope.body.x_end_m;
  provenance.porosity = slope.packing.porosity;
  provenance.target_porosity = slope.packing.target_porosity;
  s.provenance = std::move(provenance);
  return s;
}

void check_consistent(const SlopeData& s, const std::string& what) {
  const std::size_t n = s.id.size();
  auto same = [&](std::size_t m, const char* name) {
    if (m != n)
      throw IoError(what + ": " + name + " has " + std::to_string(m) + " entries, id has " +
                    std::to_string(n));
  };
  same(s.x.size(), "particles/x");
  same(s.y.size(), "particles/y");
  same(s.radius.size(), "particles/radius");
  same(s.zone.size(), "particles/zone");
  same(s.grid_column.size(), "particles/grid_column");
  same(s.grid_row.size(), "particles/grid_row");
  if (s.wall_x.size() != s.wall_y.size())
    throw IoError(what + ": walls/x has " + std::to_string(s.wall_x.size()) +
                  " entries, walls/y has " + std::to_string(s.wall_y.size()));
  if (s.ground_x.size() != s.ground_y.size())
    throw IoError(what + ": ground/x has " + std::to_string(s.ground_x.size()) +
                  " entries, ground/y has " + std::to_string(s.ground_y.size()));
  if (s.first_vertex.empty() || s.first_vertex.front() != 0)
    throw IoError(what + ": walls/first_vertex must start with 0");
  if (s.first_vertex.size() != s.wall_kind.size() + 1)
    throw IoError(what + ": walls/first_vertex has " + std::to_string(s.first_vertex.size()) +
                  " entries for " + std::to_string(s.wall_kind.size()) +
                  " polylines; need polylines + 1");
  for (std::size_t k = 0; k + 1 < s.first_vertex.size(); ++k)
    if (s.first_vertex[k + 1] < s.first_vertex[k] + 2)
      throw IoError(what + ": walls/first_vertex: polyline " + std::to_string(k) +
                    " has fewer than 2 vertices");
  if (static_cast<std::size_t>(s.first_vertex.back()) != s.wall_x.size())
    throw IoError(what + ": walls/first_vertex ends at " + std::to_string(s.first_vertex.back()) +
                  ", the walls have " + std::to_string(s.wall_x.size()) + " vertices");
}

}  // namespace runout::io
