// The tracking parameter of a stall criterion (Sudharsan & Sharma, the study's paper,
// §2.4 and Case B; DESIGN.md §2): sigma_X = X(t)/X_ref(t) - 1 for X = LESP (Ramesh et al.
// 2014, doi:10.1017/jfm.2014.297) or |BEF| (Sudharsan et al. 2022,
// doi:10.1017/jfm.2021.1149). Both criteria peak and then fall as the dynamic-stall vortex
// forms, so a drop of 5% below the reference (sigma <= sigma_ctrl = -0.05) signals onset.
//
// The tracker sees what a sensor could: one sample (t, X, alpha, alpha_dot) at a time,
// never the future. X_ref starts at kInitialReference, a placeholder far below any real X,
// so sigma is hugely positive and cannot fire; from the warm-up time t_warm on, the
// reference follows the samples:
//   max_since_warmup (Case A): X_ref = max of X over the samples with t >= t_warm;
//   max_while_pitching_away (Case B): while alpha alpha_dot > 0 (the motion increases
//     |alpha|), X_ref = running max of X over the current such phase; otherwise X_ref = X
//     (sigma = 0) and the running max restarts with the next phase. The trigger also
//     requires alpha alpha_dot > 0, so a down stroke never fires.
// Before t_warm the tracker never fires, whatever X is: a sensor still reading 0 would
// otherwise give sigma = -1 against the placeholder.
#pragma once

#include <cstdint>

#include <string_view>

namespace lbstall::control {

enum class ReferencePolicy { max_since_warmup, max_while_pitching_away };
std::string_view name(ReferencePolicy r);

struct TrackerParams {
  double sigma_ctrl = -0.05;  // --sigma-ctrl: fires at sigma <= sigma_ctrl, in (-1, 0)
  double t_warm = 0.5;        // --t-warm: no reference update and no trigger before it
  ReferencePolicy reference = ReferencePolicy::max_since_warmup;
};

class StallTracker {
 public:
  // The placeholder reference (absolute, in the units of X): LESP and |BEF| are
  // nondimensional and of order 1e-2 to 1e2 in these flows, so any real X gives sigma ~
  // X * 1e12 before the warm-up, and a reference can never be 0 (which would make sigma
  // 0/0 for X = 0).
  static constexpr double kInitialReference = 1e-12;

  // Throws std::invalid_argument naming --sigma-ctrl or --t-warm.
  explicit StallTracker(const TrackerParams& p);

  // Takes the sample at time t (t non-decreasing from call to call); true if the criterion
  // fires on it.
  bool update(double t, double x, double alpha, double alpha_dot);

  double sigma() const { return sigma_; }          // of the last sample
  double reference() const { return reference_; }  // X_ref of the last sample
  const TrackerParams& params() const { return p_; }

  // Forgets the reference: the next sample becomes it (sigma = 0) and the max builds from
  // there. No second warm-up: the warm-up is for the start transient of the run.
  void rearm();

  // What a checkpoint keeps of it (the parameters come from the run's flags).
  struct State {
    double reference = 0, sigma = 0;
    bool tracking = false;
    std::uint8_t unused[7] = {};  // the padding, named and zeroed: a checkpoint holds every byte
  };
  static_assert(sizeof(State) == 24, "State has padding a checkpoint would write uninitialised");
  State state() const { return {reference_, sigma_, tracking_}; }
  void restore(const State& s) {
    reference_ = s.reference;
    sigma_ = s.sigma;
    tracking_ = s.tracking;
  }

 private:
  TrackerParams p_;
  double reference_ = kInitialReference;
  double sigma_ = 0;
  bool tracking_ = false;  // reference_ holds a max of samples (not the placeholder)
};

}  // namespace lbstall::control
