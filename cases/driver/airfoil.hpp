// The airfoil cases' part of the driver (static_airfoil, case_a, case_b): the layout of
// nested levels round a pitching NACA airfoil (AirfoilSpec, airfoil_setup), its nose patch,
// and the LESP / BEF stall sensors read from the flow (boundary/surface.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "boundary/surface.hpp"
#include "cases/driver/body_flow.hpp"
#include "cases/driver/cli.hpp"
#include "lbm/collision.hpp"

namespace lbstall::bodyflow {

// An airfoil in a free stream along +x on nested levels refined around it: the layout the
// airfoil cases share. The body level (cells_per_chord) covers the airfoil at every angle
// in [alpha_min, alpha_max] (the swept region of a pitching run) plus `pad`, and `wake`
// more behind it; each coarser level adds `margin`; the pivot sits at the centre of a
// square domain; sponges line the outflow, top and bottom. With nose_levels > 0, that many
// finer levels (each twice as fine) nest round the region the leading edge sweeps: the
// part xi <= nose_xi of the airfoil at every angle of the range, plus nose_pad on the
// finest of them and each coarser nose level kMinMiddleMargin of its cells more (the body
// level grows to hold them). The body then lies on every level it touches (BodyFlow), and
// the stall sensors read the nose on the finest. Lengths in chords, angles in radians.
// Throws std::invalid_argument starting with the name of the flag to blame.
inline constexpr int kMaxNoseLevels = 5;
struct AirfoilSpec {
  std::string naca = "0012";
  double alpha_min = 0, alpha_max = 0;
  double re = 1000, ma = 0.1;
  int cells_per_chord = 64;  // on the body level
  int levels = 4;            // the body level and the coarser ones
  double domain = 20, pad = 0.15, margin = 0.5, sponge = 2;  // pad: at least body_clearance + 2 cells
  double wake = 0.25;        // body level beyond the trailing edge, on top of pad
  int nose_levels = 0;
  double nose_xi = 0.1, nose_pad = 0.01;
  // KBC: the only operator that runs the study's conditions (tests/test_airfoil_stability.cpp).
  CollisionKind collision = CollisionKind::kbc;
};
inline int finest_cells_per_chord(const AirfoilSpec& a) { return a.cells_per_chord << a.nose_levels; }
inline int total_levels(const AirfoilSpec& a) { return a.levels + a.nose_levels; }

// The study's airfoil (DESIGN.md §1: NACA 0012, Re = 2e5, M = 0.1) on the grid the stability
// test and the body benchmark use: 256 cells per chord, six levels, the finest level over
// the Case A sweep from 4 to 28 deg, a 16-chord domain.
AirfoilSpec pitching_study_spec();

inline double lattice_velocity(const AirfoilSpec& a) { return a.ma * std::sqrt(d2q9::cs2); }

// The layout above for spec `a`: its grid, far field and body at alpha_min with the swept poses.
Setup airfoil_setup(const AirfoilSpec& a);

// The stall sensors of an airfoil case: their flags, and one reading of them.
struct SensorOptions {
  int surface_points = 512;
  double lesp_xi = 0.3, bef_xi = 0.05;
  void add_flags(cli::Parser& cli) {
    cli.group("Sensors");
    cli.option("surface-points", surface_points, "surface sample points (uniform in s, xi = s^2), >= 64");
    cli.option("lesp-xi", lesp_xi, "LESP integrates xi <= this (chords), (0, 1]");
    cli.option("bef-xi", bef_xi, "BEF integrates xi <= this (chords), (0, 1]");
  }
  void check(const cli::Parser& cli) const {
    if (surface_points < 64 || surface_points > 100000) cli.fail("--surface-points", "must be in [64, 100000]");
    if (!(lesp_xi > 0 && lesp_xi <= 1)) cli.fail("--lesp-xi", "must be in (0, 1]");
    if (!(bef_xi > 0 && bef_xi <= 1)) cli.fail("--bef-xi", "must be in (0, 1]");
  }
};

struct SensorReading {
  boundary::SurfaceValues values;
  double lesp, bef, bef_exact;
};

// The sensors now, for a flow at Reynolds number `re` (u_ref, length: the scales).
template <typename T>
SensorReading read_sensors(const BodyFlow<T>& flow, const boundary::Surface& surface, const SensorOptions& o,
                           double u_ref, double length, double re) {
  SensorReading r{flow.measure(surface, u_ref, length), 0, 0, 0};
  r.lesp = boundary::lesp(surface, r.values, o.lesp_xi);
  r.bef = boundary::bef(surface, r.values, o.bef_xi);
  r.bef_exact = boundary::bef_exact(surface, r.values, re, o.bef_xi);
  return r;
}

// The nose patch and the wake pad of an airfoil case (AirfoilSpec): their flags, checks and
// what they set. levels < 0: the case's default (a preset's).
struct NoseOptions {
  int levels = -1;
  double xi = 0.1, pad = 0.01, wake = 0.25;
  void add_flags(cli::Parser& cli, const char* levels_help) {
    cli.option("nose-levels", levels, levels_help);
    cli.option("nose-xi", xi, "the nose levels hold the airfoil's xi <= this at every angle of the run, chords, (0, 0.5]; >= --bef-xi");
    cli.option("nose-pad", pad, "finest nose level beyond that region, chords, [0, 0.5]");
    cli.option("wake", wake, "the airfoil's level beyond the trailing edge, chords, [0, 5]");
  }
  void check(const cli::Parser& cli, const SensorOptions& sensors, bool preset_default) const {
    if (levels < (preset_default ? -1 : 0) || levels > kMaxNoseLevels)
      cli.fail("--nose-levels", preset_default ? "must be -1 (the preset's) or in [0, 5]" : "must be in [0, 5]");
    if (!(xi > 0 && xi <= 0.5)) cli.fail("--nose-xi", "must be in (0, 0.5] chords");
    if (!(pad >= 0 && pad <= 0.5)) cli.fail("--nose-pad", "must be in [0, 0.5] chords");
    if (!(wake >= 0 && wake <= 5)) cli.fail("--wake", "must be in [0, 5] chords");
    if (levels != 0 && xi < sensors.bef_xi) cli.fail("--nose-xi", "the nose patch must hold the BEF zone: must be >= --bef-xi");
  }
  void apply(AirfoilSpec& a, int default_levels) const {
    a.nose_levels = levels >= 0 ? levels : default_levels;
    a.nose_xi = xi;
    a.nose_pad = pad;
    a.wake = wake;
  }
};

// Where the stall sensors are read (BodyFlow::surface_levels): every point of the BEF zone
// (xi <= bef_xi) on the finest level at every swept pose, and every point of the LESP zone
// on some level. Empty when they are, else what is wrong, for the case to report against
// its nose-patch flag before anything runs.
template <typename T>
std::string sensor_zone_problem(const BodyFlow<T>& flow, const boundary::Surface& surface, double bef_xi, double lesp_xi) {
  const std::vector<int> level = flow.surface_levels(surface);
  int coarsest = 0;
  for (std::size_t k = 0; k < surface.size(); ++k) {
    const double xi = surface.points[k].xi;
    if (xi <= lesp_xi && level[k] < 0)
      return "a point of the LESP zone (xi = " + std::to_string(xi) + ") lies on no level with the body";
    if (xi <= bef_xi) coarsest = std::max(coarsest, level[k]);
  }
  if (coarsest > 0)
    return "the finest level does not hold the BEF zone (xi <= " + std::to_string(bef_xi) +
           ") at every angle of the run: part of it is read on level " + std::to_string(coarsest);
  return {};
}

}  // namespace lbstall::bodyflow
