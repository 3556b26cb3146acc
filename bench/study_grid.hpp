// The study's grid for bench_body and step_count: Case A's default layout, and a pitch-up
// that stays inside the angle range its refinement levels were chosen for.
#pragma once

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

#include "cases/driver/airfoil.hpp"
#include "cases/driver/body_flow.hpp"
#include "control/controller.hpp"
#include "control/kinematics.hpp"

namespace lbstall::bench {

// What case_a --preset default runs (cases/pitch_study.cpp): 256 cells per chord on the
// airfoil's level, six levels, a 40-chord domain, pad 0.08, margin 0.25, KBC, Re = 2e5,
// M = 0.1, with `nose_levels` nose levels (the preset's: 2, 1024 cells per chord at the
// nose), the finest levels over Case A's angles to t = 8.5 (4 to 27.4 deg, sampled as the
// case samples them) and the control target (11 deg).
inline bodyflow::AirfoilSpec case_a_spec(int nose_levels) {
  bodyflow::AirfoilSpec a;
  a.re = 2e5;
  a.ma = 0.1;
  a.cells_per_chord = 256;
  a.levels = 6;
  a.nose_levels = nose_levels;
  a.domain = 40;
  a.pad = 0.08;
  a.margin = 0.25;
  a.collision = CollisionKind::kbc;
  const control::PrescribedMotion motion(control::case_a_motion());
  const double t_end = 8.5;
  a.alpha_min = a.alpha_max = control::case_a_control(control::ControlMode::none).alpha_target_deg * control::kRadPerDegree;
  constexpr long kSamples = 4000;
  for (long k = 0; k <= kSamples; ++k) {
    const double alpha = motion.at(t_end * double(k) / double(kSamples)).alpha;
    a.alpha_min = std::min(a.alpha_min, alpha);
    a.alpha_max = std::max(a.alpha_max, alpha);
  }
  return a;
}

// The setup of that layout as the case makes it (moving walls fade, as case_a's default
// --wall-fade).
inline bodyflow::Setup case_a_setup(const bodyflow::AirfoilSpec& a) {
  bodyflow::Setup s = bodyflow::airfoil_setup(a);
  s.wall_fade = bodyflow::kMovingWallFade;
  return s;
}

// A pitch-up at Case A's final rate (0.05 rad per c/U) from alpha_min + 0.14 rad (about 12
// deg into the motion), time in finest steps. Throws std::invalid_argument if the body would
// leave [alpha_min, alpha_max] (the swept region, Setup::swept) within `fine_steps` steps.
inline std::function<geometry::Pose(double)> pitch_up(const bodyflow::Setup& s, const bodyflow::AirfoilSpec& a,
                                                      double fine_steps) {
  const geometry::Pose start = s.body.pose();  // at alpha_min (airfoil_setup)
  const double steps_per_t = bodyflow::finest_cells_per_chord(a) / bodyflow::lattice_velocity(a);
  constexpr double kOffset = 0.14, kRate = 0.05;
  const double alpha_end = start.alpha + kOffset + kRate * (fine_steps + 1) / steps_per_t;
  if (!(start.alpha + kOffset >= a.alpha_min && alpha_end <= a.alpha_max))
    throw std::invalid_argument("the pitch-up leaves the layout's angle range within " + std::to_string(fine_steps) +
                                " finest steps");
  return [start, steps_per_t](double steps) {
    geometry::Pose p = start;
    p.alpha = start.alpha + kOffset + kRate * steps / steps_per_t;
    p.alpha_dot = kRate / steps_per_t;
    return p;
  };
}

}  // namespace lbstall::bench
