// Shared unit-test helpers: the default tolerance and a Vec2 comparison that prints the vector got.
#pragma once

#include "herd/geometry.hpp"

#include <gtest/gtest.h>

namespace herd::test_support {

constexpr double kTol = 1e-9;

inline void expect_vec(const Vec2& got, double x, double y, double tol = kTol) {
  EXPECT_NEAR(got.x(), x, tol) << "got (" << got.x() << ", " << got.y() << ")";
  EXPECT_NEAR(got.y(), y, tol) << "got (" << got.x() << ", " << got.y() << ")";
}

}  // namespace herd::test_support
