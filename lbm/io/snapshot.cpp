#include "lbm/io/snapshot.hpp"

#include <cstdio>

#include "lbm/fields.hpp"

namespace lbstall::io {

std::string snapshot_group(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "/snapshots/%06d", index);
  return name;
}

template <typename T>
XdmfGrid write_snapshot(H5File& file, const std::string& group, const Block<T>& block, double t,
                        const Scales& s, const std::vector<double>* mask) {
  Fields f = fields(block);
  std::vector<double> w = vorticity(f, block.periodic_x(), block.periodic_y());
  // Lattice vorticity is per step; in file units it is (U/L): multiply by L/U in cells.
  const double w_scale = s.length / s.velocity;
  for (double& v : w) v *= w_scale;
  for (double& v : f.ux) v /= s.velocity;
  for (double& v : f.uy) v /= s.velocity;
  const std::size_t nx = f.nx, ny = f.ny;
  file.write_2d(group + "/rho", f.rho.data(), ny, nx);
  file.write_2d(group + "/ux", f.ux.data(), ny, nx);
  file.write_2d(group + "/uy", f.uy.data(), ny, nx);
  file.write_2d(group + "/vorticity", w.data(), ny, nx);
  std::vector<std::string> names{"rho", "ux", "uy", "vorticity"};
  if (mask) {
    file.write_2d(group + "/mask", mask->data(), ny, nx);
    names.push_back("mask");
  }
  const double spacing = 1.0 / s.length;
  file.set_attribute(group, "t", t);
  file.set_attribute(group, "origin", std::vector<double>{s.origin_x, s.origin_y});
  file.set_attribute(group, "spacing", spacing);
  return {group, t, s.origin_x, s.origin_y, spacing, nx, ny, names};
}

template <typename T>
std::vector<XdmfGrid> write_grid_snapshot(H5File& file, const std::string& group, const Grid<T>& grid, double t,
                                          const Scales& finest, const std::vector<std::vector<double>>* fluid) {
  std::vector<XdmfGrid> grids;
  for (int l = 0; l < grid.levels(); ++l) {
    const Block<T>& b = grid.block(l);
    const LevelRect& r = grid.rect(l);
    const double h = double(1 << l) / finest.length;  // cell size in file units
    // Lattice units of level l: lengths count its cells, velocities are the same on all
    // levels (acoustic scaling), so only the length scale changes.
    const Scales s{finest.length / (1 << l), finest.velocity, finest.origin_x + (r.x0 + 0.5) * h,
                   finest.origin_y + (r.y0 + 0.5) * h};
    std::vector<double> mask(static_cast<std::size_t>(b.nx()) * b.ny());
    for (int y = 0; y < b.ny(); ++y)
      for (int x = 0; x < b.nx(); ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * b.nx() + x;
        mask[k] = grid.covered(l, x, y) ? 0 : 1;
        if (fluid && l < static_cast<int>(fluid->size()) && !(*fluid)[l].empty()) mask[k] *= (*fluid)[l][k];
      }
    const std::string lg = group + "/level_" + std::to_string(l);
    grids.push_back(write_snapshot(file, lg, b, t, s, &mask));
    file.set_attribute(lg, "level", static_cast<std::int64_t>(l));
  }
  file.set_attribute(group, "t", t);
  file.set_attribute(group, "levels", static_cast<std::int64_t>(grid.levels()));
  return grids;
}

template XdmfGrid write_snapshot(H5File&, const std::string&, const Block<float>&, double, const Scales&,
                                 const std::vector<double>*);
template XdmfGrid write_snapshot(H5File&, const std::string&, const Block<double>&, double, const Scales&,
                                 const std::vector<double>*);
template std::vector<XdmfGrid> write_grid_snapshot(H5File&, const std::string&, const Grid<float>&, double,
                                                   const Scales&, const std::vector<std::vector<double>>*);
template std::vector<XdmfGrid> write_grid_snapshot(H5File&, const std::string&, const Grid<double>&, double,
                                                   const Scales&, const std::vector<std::vector<double>>*);

void save_xdmf_grids(StateWriter& out, const std::vector<XdmfGrid>& grids) {
  out.section("xdmf grids");
  out.put(std::uint64_t(grids.size()));
  for (const XdmfGrid& g : grids) {
    out.put(g.group);
    out.put(g.time);
    out.put(g.origin_x);
    out.put(g.origin_y);
    out.put(g.spacing);
    out.put(std::uint64_t(g.nx));
    out.put(std::uint64_t(g.ny));
    out.put(std::uint64_t(g.fields.size()));
    for (const std::string& f : g.fields) out.put(f);
  }
}

std::vector<XdmfGrid> load_xdmf_grids(StateReader& in) {
  in.section("xdmf grids");
  const auto n = in.get<std::uint64_t>();
  std::vector<XdmfGrid> grids;
  for (std::uint64_t k = 0; k < n; ++k) {
    XdmfGrid g;
    in.get(g.group);
    in.get(g.time);
    in.get(g.origin_x);
    in.get(g.origin_y);
    in.get(g.spacing);
    g.nx = in.get<std::uint64_t>();
    g.ny = in.get<std::uint64_t>();
    const auto fields = in.get<std::uint64_t>();
    for (std::uint64_t f = 0; f < fields; ++f) g.fields.push_back(in.get<std::string>());
    grids.push_back(std::move(g));
  }
  return grids;
}

}  // namespace lbstall::io
