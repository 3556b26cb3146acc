#include "control/kinematics.hpp"

#include <cmath>
#include <string>

#include "control/flag_error.hpp"
#include "control/jet.hpp"

namespace lbstall::control {

namespace {

// tanh(t/t_r) and its derivatives in t: sech^2 from 1/cosh^2 rather than 1 - tanh^2, which
// cancels to nothing once tanh rounds to 1 (cosh's overflow at large t gives sech^2 = 0).
Jet tanh_start(double t, double t_r) {
  const double x = t / t_r, th = std::tanh(x), ch = std::cosh(x), sech2 = 1 / (ch * ch);
  return {th, sech2 / t_r, -2 * th * sech2 / (t_r * t_r)};
}

bool is_angle(double deg) { return deg > -90 && deg < 90; }  // false for NaN

}  // namespace

std::string_view name(MotionKind k) {
  switch (k) {
    case MotionKind::constant: return "constant";
    case MotionKind::ramp: return "ramp";
    case MotionKind::gaussian_sine: return "gaussian_sine";
  }
  return "?";
}

MotionParams case_a_motion() {
  MotionParams p;
  p.kind = MotionKind::ramp;
  p.alpha0_deg = 4;
  p.pitch_rate = 0.05;
  p.t_ramp = 0.5;
  return p;
}

MotionParams case_b_motion() {
  MotionParams p;
  p.kind = MotionKind::gaussian_sine;
  p.alpha0_deg = 10;
  p.amplitude_deg = 35;
  p.omega = 0.28;
  p.t_center = 14;
  p.t_width = 14;
  p.t_ramp = 0.5;
  return p;
}

MotionParams constant_motion(double alpha_deg) {
  MotionParams p;
  p.kind = MotionKind::constant;
  p.alpha0_deg = alpha_deg;
  return p;
}

double log_cosh(double x) {
  const double a = std::abs(x);
  if (a < 1) {
    const double s = std::sinh(a / 2);
    return std::log1p(2 * s * s);  // cosh a - 1 = 2 sinh^2(a/2), without cancellation
  }
  return a + std::log1p(std::exp(-2 * a)) - std::numbers::ln2;
}

PrescribedMotion::PrescribedMotion(const MotionParams& p) : p_(p) {
  require(is_angle(p.alpha0_deg), "--alpha0", "must be in (-90, 90) degrees");
  if (p.kind != MotionKind::constant) require(p.t_ramp > 0 && p.t_ramp <= 1000, "--t-ramp", "must be in (0, 1000]");
  if (p.kind == MotionKind::ramp) require(std::abs(p.pitch_rate) <= 1, "--pitch-rate",
                                         "must be in [-1, 1] rad per c/U (at 1 the trailing edge moves at 0.75 U; the paper's is 0.05)");
  if (p.kind == MotionKind::gaussian_sine) {
    require(is_angle(p.amplitude_deg), "--amplitude", "must be in (-90, 90) degrees");
    require(p.omega > 0 && p.omega <= 5, "--omega", "must be in (0, 5] rad per c/U (the paper's is 0.28)");
    require(std::abs(p.t_center) <= 1e4, "--t-center", "must be in [-1e4, 1e4]");
    require(p.t_width > 0 && p.t_width <= 1e4, "--t-width", "must be in (0, 1e4]");
  }
  alpha0_ = p.alpha0_deg * kRadPerDegree;
  amplitude_ = p.amplitude_deg * kRadPerDegree;
}

PitchState PrescribedMotion::at(double t) const {
  if (p_.kind == MotionKind::constant || t <= 0) return {alpha0_, 0, 0};
  const Jet rest = Jet::constant(alpha0_);
  if (p_.kind == MotionKind::ramp) {
    // alpha = alpha0 + alpha_dot_0 t_r ln cosh(t/t_r): the integral of alpha_dot_0 tanh(t/t_r).
    const Jet start = tanh_start(t, p_.t_ramp);
    return {alpha0_ + p_.pitch_rate * p_.t_ramp * log_cosh(t / p_.t_ramp), p_.pitch_rate * start.value,
            p_.pitch_rate * start.d1};
  }
  // Case B: alpha0 + A g(t) sin(omega t) tanh(t/t_r), g = exp(-u^2), u = (t - t_c)/t_w.
  const double u = (t - p_.t_center) / p_.t_width, g = std::exp(-u * u), tw = p_.t_width;
  const Jet envelope{g, -2 * u * g / tw, (4 * u * u - 2) * g / (tw * tw)};
  const double s = std::sin(p_.omega * t), c = std::cos(p_.omega * t), w = p_.omega;
  const Jet carrier{s, w * c, -w * w * s};
  return (rest + amplitude_ * (envelope * carrier * tanh_start(t, p_.t_ramp))).pitch();
}

}  // namespace lbstall::control
