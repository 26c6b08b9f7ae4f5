#include <gtest/gtest.h>

#include "core/math.hpp"

using namespace ll;

TEST(Math, InverseRoundTrip) {
  Mat4 a = Mat4::translation({1, 2, 3}) * Mat4::scale({2, -3, 0.5});
  a.m[0][1] = 0.3;
  Mat4 inv;
  ASSERT_TRUE(invert(a, inv));
  Mat4 id = a * inv;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(id.m[r][c], r == c ? 1.0 : 0.0, 1e-12);
  Mat4 z{};
  EXPECT_FALSE(invert(z, inv));
}

TEST(Math, CrossAndNormalize) {
  Vec3 x{1, 0, 0}, y{0, 1, 0};
  Vec3 z = cross(x, y);
  EXPECT_DOUBLE_EQ(z.z, 1.0);
  EXPECT_DOUBLE_EQ(length(normalize(Vec3{3, 4, 0})), 1.0);
}
