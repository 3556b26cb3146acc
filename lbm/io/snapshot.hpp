// Field snapshots of a block into a run file (DESIGN.md §6: /snapshots/NNNNNN with rho, ux,
// uy, vorticity and the attributes t, origin, spacing), nondimensionalised on the way out.
#pragma once

#include <string>

#include "lbm/block.hpp"
#include "lbm/grid.hpp"
#include "lbm/io/hdf5_file.hpp"
#include "lbm/io/state.hpp"

namespace lbstall::io {

// How lattice units map to the file's units: lengths in units of `length` cells, velocities
// in units of `velocity` (lattice speed), density as is. For write_snapshot `origin` is
// the position of node (0, 0); for write_grid_snapshot it is the domain corner (the corner
// of cell (0, 0) of every level), from which each level's node positions follow.
struct Scales {
  double length = 1, velocity = 1;
  double origin_x = 0, origin_y = 0;
};

// Writes group `group` (e.g. "/snapshots/000010") and returns its XDMF description. With
// a mask (1 where the cell holds the solution, 0 where a finer level covers it) a `mask`
// dataset is added.
template <typename T>
XdmfGrid write_snapshot(H5File& file, const std::string& group, const Block<T>& block, double t,
                        const Scales& scales, const std::vector<double>* mask = nullptr);

// Every level of a refined grid: group/level_L for L = 0 (finest) ..., each with rho, ux,
// uy, vorticity, mask and the attributes t, origin, spacing, level. `finest` gives the
// scales of level 0 and the position of the domain origin (corner of cell (0, 0) of every
// level). Returns the levels' XDMF grids (one spatial collection in the sidecar). With
// `fluid` (per level: 1 fluid, 0 solid, row-major; empty for a level without walls) solid
// cells get mask 0 too.
template <typename T>
std::vector<XdmfGrid> write_grid_snapshot(H5File& file, const std::string& group, const Grid<T>& grid, double t,
                                          const Scales& finest, const std::vector<std::vector<double>>* fluid = nullptr);

// The sidecar's grid list in a checkpoint (cases/driver/checkpoint.hpp), and back.
void save_xdmf_grids(StateWriter& out, const std::vector<XdmfGrid>& grids);
std::vector<XdmfGrid> load_xdmf_grids(StateReader& in);

// "/snapshots/000042" for index 42.
std::string snapshot_group(int index);

}  // namespace lbstall::io
