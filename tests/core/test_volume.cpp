#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/volume.hpp"

#include <memory>
#include <vector>

using namespace ll;

TEST(Volume, AllocatesZeroedAndAligned) {
  Volume v({3, 4, 5}, VoxelType::Int16, Mat4::scale({0.5, 1, 2}));
  EXPECT_EQ(v.voxelCount(), 60);
  EXPECT_EQ(v.byteSize(), 120u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0u);
  for (int i = 0; i < 60; ++i) EXPECT_EQ(v.dataAs<std::int16_t>()[i], 0);
  EXPECT_DOUBLE_EQ(v.spacing().x, 0.5);
  EXPECT_DOUBLE_EQ(v.spacing().z, 2.0);
}

TEST(Volume, RefusesBadDimsBeforeAllocating) {
  EXPECT_THROW(Volume({0, 4, 5}, VoxelType::UInt8), InputError);
  EXPECT_THROW(Volume({-1, 4, 5}, VoxelType::UInt8), InputError);
  EXPECT_THROW(Volume({1ll << 40, 1ll << 40, 1ll << 40}, VoxelType::Float32), InputError);
  EXPECT_THROW(Volume({4096, 4096, 4096}, VoxelType::Float32, Mat4::identity(), 1u << 20), InputError);
}

TEST(Volume, RescaleRangeAndHistogram) {
  Volume v({4, 1, 1}, VoxelType::Int16);
  auto* p = v.dataAs<std::int16_t>();
  p[0] = 0; p[1] = 10; p[2] = 20; p[3] = 30;
  v.setRescale(2.0, -1024.0);
  auto r = v.valueRange();
  EXPECT_DOUBLE_EQ(r.min, -1024.0);
  EXPECT_DOUBLE_EQ(r.max, -964.0);
  Histogram h = v.histogram(4);
  ASSERT_EQ(h.counts.size(), 4u);
  for (auto c : h.counts) EXPECT_EQ(c, 1u);
  EXPECT_THROW((void)v.dataAs<float>(), Error);
}

TEST(Volume, OrientationCodes) {
  EXPECT_EQ(orientationCode(Mat4::identity()), "RAS");
  EXPECT_EQ(orientationCode(Mat4::scale({-1, 1, 1})), "LAS");
  EXPECT_EQ(orientationCode(Mat4::scale({-1, -1, 1})), "LPS");
  Mat4 m{};  // i -> S, j -> R, k -> A
  m.m[2][0] = 1; m.m[0][1] = 1; m.m[1][2] = 1; m.m[3][3] = 1;
  EXPECT_EQ(orientationCode(m), "SRA");
}

TEST(Volume, WorldBoundsIncludeHalfVoxel) {
  Volume v({10, 10, 10}, VoxelType::UInt8, Mat4::scale({2, 2, 2}));
  Box b = v.worldBounds();
  EXPECT_DOUBLE_EQ(b.lo.x, -1.0);
  EXPECT_DOUBLE_EQ(b.hi.x, 19.0);
}

TEST(Volume, BorrowSharesMemoryAndKeepsTheOwnerAlive) {
  auto buffer = std::make_shared<std::vector<std::int16_t>>(2 * 3 * 4, std::int16_t(7));
  std::weak_ptr<std::vector<std::int16_t>> watch = buffer;
  {
    ll::Volume v = ll::Volume::borrow({2, 3, 4}, ll::VoxelType::Int16, ll::Mat4::scale({2, 2, 2}), buffer->data(), buffer);
    buffer.reset();
    EXPECT_FALSE(watch.expired());  // the Volume holds the owner
    EXPECT_EQ(v.valueAt(1, 2, 3), 7.0);
    v.dataAs<std::int16_t>()[v.index(1, 2, 3)] = -3;
    EXPECT_EQ(watch.lock()->at(std::size_t(v.index(1, 2, 3))), -3);  // no copy: writes reach the owner
    ll::Volume moved = std::move(v);
    EXPECT_EQ(moved.valueAt(1, 2, 3), -3.0);
    EXPECT_EQ(moved.spacing().x, 2.0);
    ll::Volume copy = moved.clone();  // a clone owns its own memory
    EXPECT_NE(copy.data(), moved.data());
  }
  EXPECT_TRUE(watch.expired());
  std::int16_t one = 0;
  EXPECT_THROW(ll::Volume::borrow({0, 1, 1}, ll::VoxelType::Int16, ll::Mat4::identity(), &one, nullptr), ll::InputError);
}
