// What a body-flow case writes into its run file besides the time series: the surface
// distributions of an instant (/surface/N) and numbered field snapshots of every level with
// their XDMF sidecar (/snapshots/N, DESIGN.md §6).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "boundary/surface.hpp"
#include "cases/driver/body_flow.hpp"
#include "lbm/io/hdf5_file.hpp"
#include "lbm/io/snapshot.hpp"

namespace lbstall::bodyflow {

// Writes surface distributions as group `group` (DESIGN.md §6: s, xi, x, y, cp, cf, omega_w,
// dpds, plus rho_w and domega_dn), positions in units of `length` cells relative to the
// body's pivot, with the attributes t and alpha (degrees).
void write_surface(io::H5File& file, const std::string& group, const boundary::Surface& surface,
                   const boundary::SurfaceValues& v, const geometry::Pose& pose_in_block, double length,
                   double t);

// Numbered field snapshots of every level (solid cells masked) with the surface
// distributions of the same instant (/snapshots/N, /surface/N) and the XDMF sidecar beside
// the run file; lengths in `length` cells relative to `pivot` (finest lab cells).
template <typename T>
class SnapshotWriter {
 public:
  SnapshotWriter(const std::string& h5_path, double length, double u_ref, geometry::Vec2 pivot)
      : h5_(h5_path), xmf_(std::filesystem::path(h5_path).replace_extension(".xmf").string()),
        length_(length), scales_{length, u_ref, -pivot[0] / length, -pivot[1] / length} {}
  // Checkpoints: how many snapshots the file holds and the sidecar's list of them. Loading
  // touches no file; write_sidecar() rewrites the sidecar once the run file is cut back.
  int count() const { return count_; }
  void save_state(io::StateWriter& out) const {
    out.put(std::int32_t(count_));
    io::save_xdmf_grids(out, grids_);
  }
  void load_state(io::StateReader& in) {
    count_ = in.get<std::int32_t>();
    grids_ = io::load_xdmf_grids(in);
  }
  void write_sidecar() const { io::write_xdmf(xmf_, h5_, grids_); }
  void write(io::H5File& file, const BodyFlow<T>& flow, const boundary::Surface& surface,
             const boundary::SurfaceValues& sv, double t) {
    const geometry::RigidBody now = flow.body_now_in_block();
    const std::string group = io::snapshot_group(count_);
    write_surface(file, "/surface/" + group.substr(std::string("/snapshots/").size()), surface, sv, now.pose(),
                  length_, t);
    const std::vector<std::vector<double>> fluid = flow.fluid_masks();
    for (auto& g : io::write_grid_snapshot(file, group, flow.grid(), t, scales_, &fluid)) grids_.push_back(g);
    file.set_attribute(group, "alpha", now.pose().alpha * 180 / 3.14159265358979323846);
    ++count_;
    write_sidecar();
    file.flush();
  }

 private:
  std::string h5_, xmf_;
  double length_;
  io::Scales scales_;
  std::vector<io::XdmfGrid> grids_;
  int count_ = 0;
};

}  // namespace lbstall::bodyflow
