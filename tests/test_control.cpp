// Unit tests of control/ (no flow solver): the prescribed motions and their analytic
// derivatives, the quintic smooth step and the logistic, the sigma trackers on synthetic
// sensor signals, and the controller's reshaped alpha(t) (continuity at t*, t*_end and
// through the resumption, the trigger sample, re-arming) — DESIGN.md §1-2, Sudharsan &
// Sharma (the study's paper, DESIGN.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/kinematics.hpp"
#include "control/tracker.hpp"

using namespace lbstall::control;

namespace {

constexpr double kDeg = kRadPerDegree;

using Motion = std::function<PitchState(double)>;

// Central difference D(h) = (f(t+h) - f(t-h))/2h of an analytic derivative f'. Its error is
// (h^2/6) f''' + O(h^4) (order 2); Richardson's estimate of the error of D(h/2) is
// |D(h) - D(h/2)|/3. We allow twice that (for the O(h^4) remainder and the estimate's own
// error) plus 1e-11 for rounding (2e-16 |f| / h with |f| <= 2 rad, h/2 = 5e-3: 1e-13).
// The allowance is ~(h/2)^2 |f'''|/6 ~ 4e-6 |f'''|, far below what a real mistake costs
// (a missing or mis-weighted product-rule term is O(1e-3 - 1) here).
void expect_matches_difference(const std::function<double(double)>& f, double analytic, double t,
                               const std::string& what) {
  const double h = 1e-2;
  const auto D = [&](double hh) { return (f(t + hh) - f(t - hh)) / (2 * hh); };
  const double coarse = D(h), fine = D(h / 2);
  const double tol = 2 * std::abs(coarse - fine) / 3 + 1e-11;
  EXPECT_NEAR(fine, analytic, tol) << what << " at t = " << t;
}

// alpha_dot against differences of alpha, alpha_ddot against differences of alpha_dot.
void expect_exact_derivatives(const Motion& m, double t, const std::string& what) {
  const PitchState s = m(t);
  expect_matches_difference([&](double x) { return m(x).alpha; }, s.alpha_dot, t, what + " alpha_dot");
  expect_matches_difference([&](double x) { return m(x).alpha_dot; }, s.alpha_ddot, t, what + " alpha_ddot");
}

// One-sided limits at t0: the states at t0 - h and t0 + h differ by at most 2h times the
// next derivative of each component if the motion is continuous (C2) there. Every first
// to third derivative of alpha in these tests is below 5 rad per unit t^n (the largest
// is the smooth step's w'''(0)/T^3 |alpha_target - alpha| <= 60/27 * 0.3 ~ 0.7; the
// logistic's s''' ~ eps is negligible at the resumption's ends), so with h = 1e-6 a gap
// above 2h * 5 = 1e-5 is a jump. The quintic's alternatives would show: a cubic smooth step
// jumps alpha_ddot by 6/T^2 |delta alpha| ~ 0.2. `allowed` adds a jump the formula makes
// on purpose (the logistic's eps-sized ends).
void expect_continuous(const Motion& m, double t0, const PitchState& allowed, const std::string& what) {
  const double h = 1e-6, bound = 2 * h * 5;
  const PitchState a = m(t0 - h), b = m(t0 + h);
  EXPECT_NEAR(a.alpha, b.alpha, bound + allowed.alpha) << what << ": alpha";
  EXPECT_NEAR(a.alpha_dot, b.alpha_dot, bound + allowed.alpha_dot) << what << ": alpha_dot";
  EXPECT_NEAR(a.alpha_ddot, b.alpha_ddot, bound + allowed.alpha_ddot) << what << ": alpha_ddot";
}

// A sensor signal per sample index k (t_k = k dt) that is 1 until sample `peak`, then
// falls by `drop` per sample; LESP and |BEF| both read it.
struct PeakThenFall {
  int peak;
  double drop;
  double operator()(int k) const { return k <= peak ? 1.0 : 1.0 - drop * (k - peak); }
};

// Steps the controller through samples 0..n with the signal; returns the index of the
// first step after which the controller is blending (-1 if none).
template <typename Signal>
int run(Controller& c, const Signal& x, int n, double dt, int from = 0) {
  int fired = -1;
  for (int k = from; k <= n; ++k) {
    const auto before = c.events().size();
    c.step(k * dt, x(k), -x(k));  // BEF signed negative: the tracker must use |BEF|
    if (c.events().size() > before && fired < 0) fired = k;
  }
  return fired;
}

}  // namespace

// ---- smooth step and logistic ------------------------------------------------------------

TEST(SmoothStep, EndsAreFlatToSecondOrder) {
  // The branches at tau = 0 and 1 are exact; the polynomial itself must meet them: near 0,
  // w ~ 10 tau^3, w' ~ 30 tau^2, w'' ~ 60 tau, so at tau = 1e-6 all are below 1e-4 (the
  // 60 tau bound); symmetrically at 1 - 1e-6 (w(1 - tau) = 1 - w(tau)).
  EXPECT_EQ(smooth_step(0).value, 0);
  EXPECT_EQ(smooth_step(0).d1, 0);
  EXPECT_EQ(smooth_step(0).d2, 0);
  EXPECT_EQ(smooth_step(1).value, 1);
  EXPECT_EQ(smooth_step(1).d1, 0);
  EXPECT_EQ(smooth_step(1).d2, 0);
  const double e = 1e-6;
  const Jet lo = smooth_step(e), hi = smooth_step(1 - e);
  EXPECT_NEAR(lo.value, 0, 1e-15);
  EXPECT_NEAR(lo.d1, 0, 1e-10);
  EXPECT_NEAR(lo.d2, 0, 1e-4);
  EXPECT_NEAR(hi.value, 1, 1e-15);
  EXPECT_NEAR(hi.d1, 0, 1e-10);
  EXPECT_NEAR(hi.d2, 0, 1e-4);
  EXPECT_GT(lo.d2, 0);  // not flat by accident: w'' = 60 tau near 0
  // Midpoint by symmetry: w(1/2) = 1/2, w'(1/2) = 30/16, w''(1/2) = 0 (exact in binary).
  EXPECT_EQ(smooth_step(0.5).value, 0.5);
  EXPECT_EQ(smooth_step(0.5).d1, 30.0 / 16);
  EXPECT_EQ(smooth_step(0.5).d2, 0);
  for (double tau = 0.05; tau < 1; tau += 0.1) {
    expect_matches_difference([](double x) { return smooth_step(x).value; }, smooth_step(tau).d1, tau, "w'");
    expect_matches_difference([](double x) { return smooth_step(x).d1; }, smooth_step(tau).d2, tau, "w''");
  }
}

TEST(Logistic, StartsAtEpsAndHasExactDerivatives) {
  const double eps = 1e-6, k = std::log((1 - eps) / eps);
  // s(-k) = eps and s(k) = 1 - eps by construction of k; rounding of k (~1e-15 relative,
  // times k ~ 14) moves s by ~1e-14 relative.
  EXPECT_NEAR(logistic(-k).value, eps, 1e-12 * eps);
  EXPECT_NEAR(1 - logistic(k).value, eps, 1e-9 * eps);  // 1 - s carries 1e-16/1e-6 rounding
  EXPECT_EQ(logistic(0).value, 0.5);
  EXPECT_EQ(logistic(0).d1, 0.25);
  EXPECT_EQ(logistic(0).d2, 0);
  // No overflow far out, and the tails are exact zeros/ones of the right sign.
  EXPECT_EQ(logistic(-800).value, 0);
  EXPECT_EQ(logistic(800).value, 1);
  EXPECT_TRUE(std::isfinite(logistic(-800).d2));
  for (double g = -6; g <= 6; g += 0.7) {
    expect_matches_difference([](double x) { return logistic(x).value; }, logistic(g).d1, g, "s'");
    expect_matches_difference([](double x) { return logistic(x).d1; }, logistic(g).d2, g, "s''");
  }
}

// ---- prescribed motions -------------------------------------------------------------------

TEST(Kinematics, LogCoshIsStableAndAccurate) {
  // Against log(cosh x) where that is accurate (|x| in [0.5, 20]): 1e-15 relative (a few ulp).
  for (double x : {-20.0, -3.0, 0.5, 0.999, 1.0, 1.001, 5.0, 20.0})
    EXPECT_NEAR(log_cosh(x), std::log(std::cosh(x)), 1e-15 * std::log(std::cosh(x))) << x;
  // Large x, where cosh overflows: ln cosh x = x - ln 2 + O(e^-2x), exact to rounding.
  EXPECT_DOUBLE_EQ(log_cosh(1000), 1000 - std::numbers::ln2);
  // Small x: ln cosh x = x^2/2 - x^4/12 + x^6/45 - ...; at x = 1e-6 the x^6 term is 4e-25
  // relative, so the two-term series is exact to rounding and 1e-14 relative is a few ulp.
  // (log(cosh x) gets only ~3 digits here: 1 + 5e-13 rounds at 2e-16.)
  const double x = 1e-6;
  EXPECT_NEAR(log_cosh(x), x * x / 2 - x * x * x * x / 12, 1e-14 * x * x / 2);
}

TEST(Kinematics, CaseAMatchesItsClosedForm) {
  const PrescribedMotion a(case_a_motion());
  // DESIGN §1: alpha(8.5) ~ 27.4 deg. The closed form 4 deg + 0.05 * 0.5 * ln cosh(17) rad
  // gives 27.3578 deg; 1e-4 deg is the digits quoted.
  EXPECT_NEAR(a.at(8.5).alpha / kDeg, 27.3578, 1e-4);
  EXPECT_NEAR(a.at(8.5).alpha_dot, 0.05, 1e-15);  // tanh(17) = 1 - 3.4e-15
  // Rest before the start, continuous alpha and alpha_dot at t = 0; finite far out.
  EXPECT_EQ(a.at(-1).alpha, 4 * kDeg);
  EXPECT_EQ(a.at(0).alpha_dot, 0);
  const PitchState far = a.at(1000);
  EXPECT_TRUE(std::isfinite(far.alpha) && std::isfinite(far.alpha_ddot));
  EXPECT_NEAR(far.alpha, 4 * kDeg + 0.05 * (1000 - 0.5 * std::numbers::ln2), 1e-12);
  const Motion m = [&](double t) { return a.at(t); };
  for (double t = 0.05; t < 12; t += 0.37) expect_exact_derivatives(m, t, "case A");
}

TEST(Kinematics, CaseBDerivativesAreExact) {
  const PrescribedMotion b(case_b_motion());
  const Motion m = [&](double t) { return b.at(t); };
  for (double t = 0.05; t < 30; t += 0.37) expect_exact_derivatives(m, t, "case B");
  EXPECT_EQ(b.at(0).alpha, 10 * kDeg);
  const PrescribedMotion c(constant_motion(7));
  EXPECT_EQ(c.at(3).alpha, 7 * kDeg);
  EXPECT_EQ(c.at(3).alpha_dot, 0);
}

namespace {

// Case B's alpha(t) and alpha_dot(t) written here from DESIGN §1 alone (not through the
// code's PrescribedMotion): alpha = a0 + A g sin(w t) tanh(t / tr), g = exp(-((t - tc)/tw)^2),
// a0 = 10 deg, A = 35 deg, w = 0.28, tc = tw = 14, tr = 0.5; radians.
double design_case_b_alpha(double t) {
  const double g = std::exp(-std::pow((t - 14) / 14, 2));
  return (10 + 35 * g * std::sin(0.28 * t) * std::tanh(t / 0.5)) * kDeg;
}
double design_case_b_alpha_dot(double t) {
  const double g = std::exp(-std::pow((t - 14) / 14, 2)), dg = -2 * (t - 14) / (14 * 14) * g;
  const double th = std::tanh(t / 0.5), dth = (1 - th * th) / 0.5;
  const double s = std::sin(0.28 * t), ds = 0.28 * std::cos(0.28 * t);
  return 35 * kDeg * (dg * s * th + g * ds * th + g * s * dth);
}
// The root of f in [lo, hi] (f changes sign there) by bisection to 1e-13.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  const bool rising = f(lo) < 0;
  EXPECT_NE(f(lo) < 0, f(hi) < 0) << "no sign change in [" << lo << ", " << hi << "]";
  while (hi - lo > 1e-13) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) < 0) == rising ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(Kinematics, CaseBDefaultsGiveTheDesignExtremes) {
  // The reference extremes are the roots of DESIGN §1's formula's own derivatives (above):
  // the crest and the trough where alpha_dot = 0, the extreme rates where alpha_ddot = 0
  // (alpha_ddot by a central difference of the analytic alpha_dot, h = 1e-5: error ~1e-11).
  // The brackets are where DESIGN §1 places them. The code's motion, sampled every 1e-4,
  // must find the same: near an extremum the sampled value is within (1/2)|f''|(5e-5)^2 <
  // 1e-8 of the peak, the located time within 5e-5 of the root.
  const auto alpha_ddot = [](double t) {
    return (design_case_b_alpha_dot(t + 1e-5) - design_case_b_alpha_dot(t - 1e-5)) / 2e-5;
  };
  const double t_crest = bisect(design_case_b_alpha_dot, 5, 8), t_trough = bisect(design_case_b_alpha_dot, 15, 18);
  const double t_rate_min = bisect(alpha_ddot, 10, 13), t_rate_max = bisect(alpha_ddot, 19, 23);
  const PrescribedMotion b(case_b_motion());
  struct Extreme {
    double value = 0, t = 0;
  };
  Extreme crest{-1e9}, trough{1e9}, rate_min{1e9}, rate_max{-1e9}, rate_max_after{-1e9};
  for (int i = 0; i <= 300000; ++i) {
    const double t = i * 1e-4;
    const PitchState s = b.at(t);
    if (t <= 10 && s.alpha > crest.value) crest = {s.alpha, t};
    if (t >= 10 && t <= 20 && s.alpha < trough.value) trough = {s.alpha, t};
    if (t <= 20 && s.alpha_dot < rate_min.value) rate_min = {s.alpha_dot, t};
    if (t <= 20 && s.alpha_dot > rate_max.value) rate_max = {s.alpha_dot, t};
    if (s.alpha_dot > rate_max_after.value) rate_max_after = {s.alpha_dot, t};
  }
  std::printf("crest %.4f deg at t = %.4f, trough %.4f deg at t = %.4f\n", crest.value / kDeg, crest.t,
              trough.value / kDeg, trough.t);
  std::printf("alpha_dot on [0, 20]: min %.5f at %.3f, max %.5f at %.3f; max on [0, 30]: %.5f at %.3f\n",
              rate_min.value, rate_min.t, rate_max.value, rate_max.t, rate_max_after.value, rate_max_after.t);
  EXPECT_NEAR(crest.value, design_case_b_alpha(t_crest), 1e-8);
  EXPECT_NEAR(crest.t, t_crest, 5.01e-5);
  EXPECT_NEAR(trough.value, design_case_b_alpha(t_trough), 1e-8);
  EXPECT_NEAR(trough.t, t_trough, 5.01e-5);
  EXPECT_NEAR(rate_min.value, design_case_b_alpha_dot(t_rate_min), 1e-8);
  EXPECT_NEAR(rate_min.t, t_rate_min, 5.01e-5);
  // Within the run (t <= 20) alpha_dot still rises at its end (alpha_ddot(20) > 0), so its
  // largest value there is alpha_dot(20); DESIGN's 0.136 is the formula's maximum, at the
  // root of alpha_ddot past the default --t-end 20.
  EXPECT_GT(alpha_ddot(20), 0);
  EXPECT_EQ(rate_max.t, 20.0);
  EXPECT_NEAR(rate_max.value, design_case_b_alpha_dot(20), 1e-12);
  EXPECT_NEAR(rate_max_after.value, design_case_b_alpha_dot(t_rate_max), 1e-8);
  EXPECT_NEAR(rate_max_after.t, t_rate_max, 5.01e-5);
  // DESIGN §1's rounded figures, at their own precision.
  EXPECT_NEAR(crest.value / kDeg, 35.5, 0.05);
  EXPECT_NEAR(crest.t, 6.6, 0.05);
  EXPECT_NEAR(trough.value / kDeg, -24, 0.5);  // "~ -24" is -23.76 rounded to an integer
  EXPECT_NEAR(trough.t, 16.5, 0.05);
  EXPECT_NEAR(rate_min.value, -0.167, 5e-4);
  EXPECT_NEAR(rate_max_after.value, 0.136, 5e-4);
}

// ---- trackers -------------------------------------------------------------------------------

TEST(Tracker, FivePercentDropFiresAtTheRightSample) {
  // Peak 1 at sample 300 (t = 3), then -0.0007 per sample: sigma = -0.049 at 70 samples
  // past the peak (4.9%: must not fire), -0.0497 at 71, -0.0504 at 72 (fires). The steps
  // keep sigma 7e-4 away from the threshold, far above rounding (1e-16).
  StallTracker tr({-0.05, 0.5, ReferencePolicy::max_since_warmup});
  const PeakThenFall x{300, 0.0007};
  int fired = -1;
  for (int k = 0; k <= 1000 && fired < 0; ++k) {
    if (tr.update(k * 0.01, x(k), 0.1, 0.05)) fired = k;
    if (k == 370) {
      EXPECT_NEAR(tr.sigma(), -0.049, 1e-12);
    }
  }
  EXPECT_EQ(fired, 372);
  EXPECT_NEAR(tr.sigma(), -0.0504, 1e-12);
  EXPECT_EQ(tr.reference(), 1.0);
}

TEST(Tracker, NothingFiresBeforeTheWarmUpAndItsSamplesAreNotTheReference) {
  // A start transient: X = 10 falling to 1 by t = 0.4, and a zero reading at t = 0; then
  // X = 1 flat. Before t_warm = 0.5 sigma is X/1e-12 - 1 (huge) or -1 (X = 0) and must not
  // fire; after, the max is taken over t >= t_warm only, so the flat 1 is the reference.
  // Were the transient's 10 kept, sigma would be -0.9 and fire.
  StallTracker tr({-0.05, 0.5, ReferencePolicy::max_since_warmup});
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 0.01;
    const double x = k == 0 ? 0.0 : t < 0.4 ? 10 - 9 * t / 0.4 : 1.0;
    EXPECT_FALSE(tr.update(t, x, 0.1, 0.05)) << "t = " << t;
    if (t < 0.5) {
      EXPECT_EQ(tr.reference(), StallTracker::kInitialReference);
    }
  }
  EXPECT_EQ(tr.reference(), 1.0);
  EXPECT_EQ(tr.sigma(), 0.0);
}

TEST(Tracker, CaseBDownStrokeCannotFireAndThePhaseMaxRestarts) {
  // alpha = sin t, alpha_dot = cos t: alpha alpha_dot > 0 on (0, pi/2) and (pi, 3pi/2).
  // X rises 1 -> 2 on the first up stroke, falls to 0.5 (-75%) on the down stroke (must
  // not fire; sigma = X/X - 1 = 0 exactly), then in the next pitching-away phase rises to
  // 1 at pi + 0.5 and falls by 0.2 per unit t: 5% below the new phase max at pi + 0.75. A
  // max kept from the first phase (2) would fire at once (sigma = -0.75 at t = pi).
  StallTracker tr({-0.05, 0.5, ReferencePolicy::max_while_pitching_away});
  const double pi = std::numbers::pi, dt = 1e-3;
  auto X = [&](double t) {
    if (t < pi / 2) return 1 + t / (pi / 2);
    if (t < pi) return 2 - 1.5 * (t - pi / 2) / (pi / 2);
    if (t < pi + 0.5) return 0.5 + (t - pi);
    return 1 - 0.2 * (t - pi - 0.5);
  };
  double t_fired = NAN;
  for (int k = 0; k <= 5000 && std::isnan(t_fired); ++k) {
    const double t = k * dt;
    if (tr.update(t, X(t), std::sin(t), std::cos(t))) t_fired = t;
    if (t > pi / 2 && t < pi) {
      EXPECT_EQ(tr.sigma(), 0.0) << "down stroke, t = " << t;
    }
  }
  // The first sample at or past pi + 0.75 (one sample of slack for the rounding of t).
  EXPECT_GE(t_fired, pi + 0.75 - 1e-12);
  EXPECT_LT(t_fired, pi + 0.75 + dt);
  // A drop on a down stroke alone: X falls 50% while alpha alpha_dot < 0 — no trigger.
  StallTracker down({-0.05, 0.5, ReferencePolicy::max_while_pitching_away});
  for (int k = 0; k <= 100; ++k) EXPECT_FALSE(down.update(1 + k * 0.01, 1 - 0.005 * k, 0.3, -0.1));
  // And a zero reading on a down stroke (sigma = -1 against the floor) does not fire either:
  // the alpha alpha_dot > 0 condition is not only implied by sigma = 0.
  EXPECT_FALSE(down.update(3, 0.0, 0.3, -0.1));
  EXPECT_EQ(down.sigma(), -1.0);
}

TEST(Tracker, RearmForgetsTheReference) {
  StallTracker tr({-0.05, 0.5, ReferencePolicy::max_since_warmup});
  tr.update(1, 2.0, 0.1, 0.1);
  EXPECT_TRUE(tr.update(1.1, 1.8, 0.1, 0.1));  // -10%
  tr.rearm();
  EXPECT_FALSE(tr.update(1.2, 1.8, 0.1, 0.1));  // the new reference, sigma = 0
  EXPECT_EQ(tr.sigma(), 0.0);
  EXPECT_EQ(tr.reference(), 1.8);
}

// ---- controller ---------------------------------------------------------------------------

TEST(Controller, CaseATriggersBlendsAndHolds) {
  // Case A kinematics and control by LESP; the signal peaks at t = 3 and falls 0.0007 per
  // step (dt = 0.01), so the trigger is at sample 372 as in the tracker test.
  const PrescribedMotion motion(case_a_motion());
  Controller c(case_a_control(ControlMode::lesp), motion);
  EXPECT_TRUE(std::isnan(c.first_event().t_trigger));
  const double dt = 0.01;
  const int fired = run(c, PeakThenFall{300, 0.0007}, 1500, dt);
  EXPECT_EQ(fired, 372);
  ASSERT_EQ(c.events().size(), 1u);
  const ControlEvent e = c.first_event();
  EXPECT_EQ(e.t_trigger, 372 * dt);
  EXPECT_EQ(e.alpha_trigger, motion.at(372 * dt).alpha);
  EXPECT_EQ(e.t_end_control, e.t_trigger + 3);
  EXPECT_TRUE(std::isnan(e.t_rearm));
  EXPECT_EQ(c.state(), ControlState::holding);
  // Holds alpha_target = 11 deg exactly after t*_end, with zero rates.
  const PitchState held = c.command(e.t_end_control + 0.5);
  EXPECT_EQ(held.alpha, 11 * kDeg);
  EXPECT_EQ(held.alpha_dot, 0);
  EXPECT_EQ(held.alpha_ddot, 0);
  // C2 at t* and t*_end (Case A's ends are exact: no allowance), exact derivatives inside.
  const Motion m = [&](double t) { return c.command(t); };
  expect_continuous(m, e.t_trigger, {}, "t*");
  expect_continuous(m, e.t_end_control, {}, "t*_end");
  for (double t = e.t_trigger + 0.05; t < e.t_end_control; t += 0.29) expect_exact_derivatives(m, t, "blend");
  // Halfway through the blend: w(1/2) = 1/2.
  const double mid = e.t_trigger + 1.5;
  EXPECT_NEAR(c.command(mid).alpha, 0.5 * (motion.at(mid).alpha + 11 * kDeg), 1e-15);
}

TEST(Controller, ModeChoosesTheCriterionAndNoneNeverFires) {
  // BEF reads the falling signal (negative: |BEF| is tracked), LESP stays flat: `bef`
  // fires, `lesp` does not, `none` never does, and every mode reports both sigmas.
  const PrescribedMotion motion(case_a_motion());
  const PeakThenFall x{300, 0.0007};
  for (ControlMode mode : {ControlMode::none, ControlMode::bef, ControlMode::lesp}) {
    Controller c(case_a_control(mode), motion);
    for (int k = 0; k <= 600; ++k) c.step(k * 0.01, 1.0, -x(k));
    EXPECT_EQ(c.events().size(), mode == ControlMode::bef ? 1u : 0u) << name(mode);
    EXPECT_EQ(c.sigma_lesp(), 0.0);
    if (mode != ControlMode::bef) {  // the tracker keeps running: 300 steps * 0.0007 = -21%
      EXPECT_NEAR(c.sigma_bef(), -0.21, 1e-12);
      EXPECT_EQ(c.state(), ControlState::armed);
    }
  }
  Controller c(case_a_control(ControlMode::none), motion);
  c.step(1, 1, 1);
  EXPECT_THROW(c.step(0.5, 1, 1), std::logic_error);
}

TEST(Controller, CaseBResumesContinuouslyAndRearms) {
  // Case B control (phase reference, resume) on the Case A ramp, whose alpha alpha_dot > 0
  // throughout, so that the re-armed tracker can fire again: trigger at sample 372
  // (t = 3.72), blend to t*_end = 6.72, resume until s = 1 - eps at 6.72 + 2 k L = 17.77.
  const PrescribedMotion motion(case_a_motion());
  const ControllerParams p = case_b_control(ControlMode::lesp);
  Controller c(p, motion);
  const double dt = 0.01, eps = p.resume_epsilon, L = p.resume_length, k = std::log((1 - eps) / eps);
  EXPECT_DOUBLE_EQ(c.resume_offset(), k);
  // Peak at 300, and a second, lower peak (0.5) at sample 2000 (t = 20) falling again.
  const auto x = [](int i) { return i < 1500 ? PeakThenFall{300, 0.0007}(i) : 0.5 * PeakThenFall{2000, 0.0007}(i); };
  std::vector<ControlState> states;
  for (int i = 0; i <= 2200; ++i) {
    c.step(i * dt, x(i), x(i));
    states.push_back(c.state());
  }
  ASSERT_EQ(c.events().size(), 2u);
  const ControlEvent e = c.events()[0];
  EXPECT_EQ(e.t_trigger, 372 * dt);
  EXPECT_DOUBLE_EQ(e.t_rearm, e.t_end_control + 2 * k * L);
  std::printf("resumption: t*_end = %.2f, re-armed at %.4f (2 k L = %.4f)\n", e.t_end_control, e.t_rearm,
              2 * k * L);
  // The state sequence: armed, blending, resuming, armed, blending, by the plan's clock.
  for (int i = 0; i <= 2200; ++i) {
    const double t = i * dt;
    const ControlState want = t < e.t_trigger       ? ControlState::armed
                              : t < e.t_end_control ? ControlState::blending
                              : t < e.t_rearm       ? ControlState::resuming
                              : t < c.events()[1].t_trigger ? ControlState::armed
                                                            : ControlState::blending;
    ASSERT_EQ(states[i], want) << "t = " << t;
  }
  // Second trigger: the re-arm (t = 17.77) restarts the reference on the 0.5 plateau,
  // which is the new max, and the fall past sample 2000 fires 72 samples later. (Without
  // the restart the first phase's max of 1 would have fired at the re-arm, sigma = -0.5.)
  EXPECT_EQ(c.events()[1].t_trigger, 2072 * dt);

  // alpha through the first control: exactly C2 at t*; at t*_end and at the re-arm the
  // logistic's ends give jumps of eps-size (with finite eps): alpha by eps |delta alpha|,
  // alpha_dot by eps (|alpha_dot_p| + |delta alpha|/L), alpha_ddot by eps (|alpha_ddot_p|
  // + 2|alpha_dot_p|/L + |delta alpha|/L^2), delta alpha = alpha_prescribed - alpha_target.
  // We allow twice that (the (1 - eps) factors and s'' = s'(1 - 2s) round it up).
  // Hold the plan of the first event to probe it: a controller that saw only its samples.
  Controller first(p, motion);
  for (int i = 0; i <= 1800; ++i) first.step(i * dt, x(i), x(i));
  ASSERT_EQ(first.events().size(), 1u);
  const Motion m = [&](double t) { return first.command(t); };
  const auto eps_jump = [&](double t) {
    const PitchState pr = motion.at(t);
    const double da = std::abs(pr.alpha - p.alpha_target_deg * kDeg);
    return PitchState{2 * eps * da, 2 * eps * (std::abs(pr.alpha_dot) + da / L),
                      2 * eps * (std::abs(pr.alpha_ddot) + 2 * std::abs(pr.alpha_dot) / L + da / (L * L))};
  };
  expect_continuous(m, e.t_trigger, {}, "t*");
  expect_continuous(m, e.t_end_control, eps_jump(e.t_end_control), "t*_end");
  expect_continuous(m, e.t_rearm, eps_jump(e.t_rearm), "re-arm");
  // The start of the resumption is eps-close, not (1 - eps)-far: "-k", not the paper's "+k".
  const double just_after = e.t_end_control + 1e-9;
  const double offset = first.command(just_after).alpha - p.alpha_target_deg * kDeg;
  const double expected = eps * (motion.at(just_after).alpha - p.alpha_target_deg * kDeg);
  EXPECT_NEAR(offset, expected, 1e-3 * std::abs(expected));  // (1 - eps) and the 1e-9 shift
  // Exact derivatives all through the resumption (where the logistic moves: gamma in
  // [-k, k] spans t*_end + [0, 2 k L]).
  for (double t = e.t_end_control + 0.05; t < e.t_rearm; t += 0.31) expect_exact_derivatives(m, t, "resume");
  // Re-armed: the prescribed motion exactly.
  EXPECT_EQ(first.command(e.t_rearm + 0.1).alpha, motion.at(e.t_rearm + 0.1).alpha);
}

TEST(Controller, CaseBNegativeStrokeBlendsToMinusTheTarget) {
  // DESIGN.md §2: "the target takes the sign of alpha at the trigger: a trigger while alpha
  // < 0 (Case B's negative stroke) blends to -alpha_target". Case B's default motion has
  // alpha < 0, alpha_dot < 0 on t in (12.27, 16.505) (alpha crosses 0 at 12.27: 10 deg +
  // 35 deg g sin(0.28 t) tanh = 0 there); X = 1 flat until t = 14, then -0.0007 per sample
  // (dt = 0.01): 5% below the phase's max at sample 1472, as in the tests above. Before,
  // X is flat: sigma = 0 everywhere, no trigger on the up stroke.
  const PrescribedMotion motion(case_b_motion());
  const ControllerParams p = case_b_control(ControlMode::bef);
  Controller c(p, motion);
  const double dt = 0.01;
  const int fired = run(c, PeakThenFall{1400, 0.0007}, 1500, dt);
  ASSERT_EQ(fired, 1472);
  const ControlEvent e = c.first_event();
  ASSERT_LT(e.alpha_trigger, 0);
  ASSERT_LT(motion.at(e.t_trigger).alpha_dot, 0);
  const double target = -p.alpha_target_deg * kDeg;
  EXPECT_EQ(c.target_of(e), target);
  // Halfway: w(1/2) = 1/2 between the prescribed motion and -11 deg (a +11 deg target
  // would put it 11 deg higher); 1e-15 is rounding of numbers below 0.5 rad.
  const double mid = e.t_trigger + 0.5 * p.blend_time;
  EXPECT_NEAR(c.command(mid).alpha, 0.5 * (motion.at(mid).alpha + target), 1e-15);
  // At t*_end alpha reaches -11 deg with zero rates (w(1) = 1, w' = w'' = 0): 1e-9 before
  // it, w differs from 1 by 10 (1e-9/3)^3 ~ 4e-28, and w' is ~1e-18.
  const PitchState end = c.command(e.t_end_control - 1e-9);
  EXPECT_NEAR(end.alpha, target, 1e-15);
  EXPECT_NEAR(end.alpha_dot, 0, 1e-12);
  // The resumption starts from -11 deg: eps of the way to the prescribed motion.
  const double just_after = e.t_end_control + 1e-9;
  const double expected = p.resume_epsilon * (motion.at(just_after).alpha - target);
  EXPECT_NEAR(c.command(just_after).alpha - target, expected, 1e-3 * std::abs(expected));
  // C2 at t* exactly; at t*_end up to the logistic's eps-sized start (the allowance of
  // CaseBResumesContinuouslyAndRearms): the blend must end where the resumption starts,
  // which a target signed in one branch and not in the other would break by 22 deg.
  const Motion m = [&](double t) { return c.command(t); };
  expect_continuous(m, e.t_trigger, {}, "t* (negative stroke)");
  const PitchState pr = motion.at(e.t_end_control);
  const double da = std::abs(pr.alpha - target), eps = p.resume_epsilon, L = p.resume_length;
  expect_continuous(m, e.t_end_control,
                    {2 * eps * da, 2 * eps * (std::abs(pr.alpha_dot) + da / L),
                     2 * eps * (std::abs(pr.alpha_ddot) + 2 * std::abs(pr.alpha_dot) / L + da / (L * L))},
                    "t*_end (negative stroke)");
  for (double t = e.t_trigger + 0.05; t < e.t_end_control; t += 0.29) expect_exact_derivatives(m, t, "blend to -target");
}

TEST(Controller, HoldOnANegativeRampHoldsMinusTheTarget) {
  // Case A's hold with the sign rule: a ramp down from -4 deg at -0.05 rad per c/U (alpha
  // < 0 throughout), the LESP signal of the Case A test (fires at sample 372): alpha goes
  // to -11 deg and stays, exactly.
  MotionParams down = case_a_motion();
  down.alpha0_deg = -4;
  down.pitch_rate = -0.05;
  const PrescribedMotion motion(down);
  Controller c(case_a_control(ControlMode::lesp), motion);
  ASSERT_EQ(run(c, PeakThenFall{300, 0.0007}, 1000, 0.01), 372);
  EXPECT_EQ(c.command(c.first_event().t_end_control + 0.5).alpha, -11 * kDeg);
}

TEST(Controller, BadParametersNameTheirFlag) {
  const auto expect_flag = [](const std::function<void()>& make, const std::string& flag) {
    try {
      make();
      ADD_FAILURE() << flag << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(flag + ": ", 0), 0u) << e.what();
    }
  };
  const auto controller = [](auto edit) {
    return [edit] {
      ControllerParams p = case_b_control(ControlMode::bef);
      edit(p);
      Controller c(p, PrescribedMotion(case_b_motion()));
    };
  };
  const auto motion = [](auto edit) {
    return [edit] {
      MotionParams m = case_b_motion();
      edit(m);
      PrescribedMotion pm(m);
    };
  };
  expect_flag(controller([](ControllerParams& p) { p.alpha_target_deg = 90; }), "--alpha-target");
  // A magnitude: a negative one would silently mean its absolute value.
  expect_flag(controller([](ControllerParams& p) { p.alpha_target_deg = -11; }), "--alpha-target");
  expect_flag(controller([](ControllerParams& p) { p.alpha_target_deg = NAN; }), "--alpha-target");
  expect_flag(controller([](ControllerParams& p) { p.blend_time = 0; }), "--blend-time");
  expect_flag(controller([](ControllerParams& p) { p.blend_time = INFINITY; }), "--blend-time");
  expect_flag(controller([](ControllerParams& p) { p.tracking.t_warm = -1; }), "--t-warm");
  expect_flag(controller([](ControllerParams& p) { p.tracking.sigma_ctrl = 0; }), "--sigma-ctrl");
  expect_flag(controller([](ControllerParams& p) { p.tracking.sigma_ctrl = -1; }), "--sigma-ctrl");
  expect_flag(controller([](ControllerParams& p) { p.resume_length = 0; }), "--resume-length");
  expect_flag(controller([](ControllerParams& p) { p.resume_epsilon = 0.5; }), "--resume-epsilon");
  expect_flag(controller([](ControllerParams& p) { p.resume_epsilon = 0; }), "--resume-epsilon");
  expect_flag([] { parse_control_mode("x"); }, "--control");
  expect_flag(motion([](MotionParams& m) { m.alpha0_deg = -95; }), "--alpha0");
  expect_flag(motion([](MotionParams& m) { m.amplitude_deg = NAN; }), "--amplitude");
  expect_flag(motion([](MotionParams& m) { m.omega = 0; }), "--omega");
  expect_flag(motion([](MotionParams& m) { m.t_width = -1; }), "--t-width");
  expect_flag(motion([](MotionParams& m) { m.t_ramp = 0; }), "--t-ramp");
  expect_flag(motion([](MotionParams& m) { m.t_center = NAN; }), "--t-center");
  expect_flag(
      [] {
        MotionParams m = case_a_motion();
        m.pitch_rate = INFINITY;
        PrescribedMotion pm(m);
      },
      "--pitch-rate");
  try {
    parse_control_mode("x");
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--control: unknown mode 'x' (none, bef, lesp)");
  }
  EXPECT_EQ(parse_control_mode("lesp"), ControlMode::lesp);
  // Hold ignores the resumption's parameters (Case A has no such flags).
  ControllerParams a = case_a_control(ControlMode::bef);
  a.resume_epsilon = 0;
  EXPECT_NO_THROW(Controller(a, PrescribedMotion(case_a_motion())));
}

TEST(Controller, SavedAndLoadedMidResumptionContinuesBitwise) {
  // A checkpoint (cases/driver/checkpoint.hpp) of the controller while it resumes, loaded into a
  // fresh controller of the same parameters: the two then command bitwise the same alpha,
  // alpha_dot, alpha_ddot, states and events through the re-arm and the second trigger
  // (the Case B scenario of the test above).
  const PrescribedMotion motion(case_a_motion());
  const ControllerParams p = case_b_control(ControlMode::lesp);
  const auto x = [](int i) { return i < 1500 ? PeakThenFall{300, 0.0007}(i) : 0.5 * PeakThenFall{2000, 0.0007}(i); };
  const double dt = 0.01;
  Controller a(p, motion);
  int i = 0;
  for (; a.state() != ControlState::resuming || i < 900; ++i) a.step(i * dt, x(i), x(i));
  lbstall::io::StateWriter w;
  a.save_state(w);
  Controller b(p, motion);
  lbstall::io::StateReader r(w.bytes());
  b.load_state(r);
  r.finish();
  for (; i <= 2200; ++i) {
    const PitchState pa = a.step(i * dt, x(i), x(i)), pb = b.step(i * dt, x(i), x(i));
    ASSERT_EQ(pa.alpha, pb.alpha) << i;
    ASSERT_EQ(pa.alpha_dot, pb.alpha_dot) << i;
    ASSERT_EQ(pa.alpha_ddot, pb.alpha_ddot) << i;
    ASSERT_EQ(a.state(), b.state()) << i;
    ASSERT_EQ(a.sigma_lesp(), b.sigma_lesp()) << i;
  }
  ASSERT_EQ(a.events().size(), 2u);
  ASSERT_EQ(b.events().size(), 2u);
  EXPECT_EQ(a.events()[1].t_trigger, b.events()[1].t_trigger);
  // A damaged image is refused, not loaded.
  std::vector<unsigned char> bad = w.bytes();
  bad.resize(bad.size() / 2);
  lbstall::io::StateReader short_reader(bad);
  Controller c(p, motion);
  EXPECT_THROW(c.load_state(short_reader), lbstall::io::StateError);
}
