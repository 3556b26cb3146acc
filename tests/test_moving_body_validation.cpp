// Validation (ctest -L validation, not the default suite): a moving-body bound the code
// misses today, kept as a failing test so that it shows (issue 15: where the code is
// outside a band the test fails, and the README says so).
#include <gtest/gtest.h>

#include "cases/driver/body_flow.hpp"
#include "tests/moving_cylinder.hpp"

using namespace lbstall;

TEST(MovingBodyValidation, CylinderBinaryPairWithinTwoPercent) {
  // The Galilean pair as the cylinder binary runs it: the body at rest does not fade its
  // wall cells, the moving one does (bodyflow::kMovingWallFade). The bound, 2% per
  // window of 0.5 D/U. Measured: KBC 1.06%; RR 2.18% (FAILS), in the window at 3.5 D/U
  // where the drag of this periodic box swings fastest (1.27 against 2.4-2.6 around it)
  // and the fade's first-order bias (the fixed cylinder fading vs not: up to 2.0% per
  // window) shifts its phase. Both frames fading: <= 0.64% (test_moving_body.cpp).
  for (CollisionKind kind : {CollisionKind::rr, CollisionKind::kbc})
    EXPECT_LT(lbstall::testing::galilean_pair_difference(kind, 0), 0.02) << name(kind);
}
