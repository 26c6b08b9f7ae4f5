// The one parser of number lists and sizes, and the name tables beside the enums.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/names.hpp"
#include "render/kernel/camera_setup.hpp"
#include "scene/parse.hpp"

using namespace ll;

TEST(SceneParse, NumberListsExactAndBounded) {
  auto v = scene::parseNumberList("256,200.5,-120,1e1", "--lens", "X,Y,R[,SOFT]", 3, 4);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_DOUBLE_EQ(v[0], 256);
  EXPECT_DOUBLE_EQ(v[1], 200.5);
  EXPECT_DOUBLE_EQ(v[2], -120);
  EXPECT_DOUBLE_EQ(v[3], 10);
  EXPECT_DOUBLE_EQ(scene::parseNumberList("+3", "--x", "N")[0], 3);
  for (const char* bad : {"", "1,,2", "1,2,", "a,b,c", "1, 2", "1;2;3", "nan,1,2", "inf,1,2", "1,2,3,4,5", "1,2"}) {
    try {
      scene::parseNumberList(bad, "--lens", "X,Y,R[,SOFT] in pixels", 3, 4);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--lens");
      EXPECT_NE(std::string(e.what()).find("X,Y,R[,SOFT] in pixels"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneParse, SizesWxHOrN) {
  auto s = scene::parseSize("640x480", "--size");
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  s = scene::parseSize("96", "--size");
  EXPECT_EQ(s.width, 96);
  EXPECT_EQ(s.height, 96);
  s = scene::parseSize("32X16", "--size");
  EXPECT_EQ(s.width, 32);
  EXPECT_EQ(s.height, 16);
  for (const char* bad : {"", "0x3", "12y12", "x12", "12x", "3x4x5", "-5", "16385", "1.5x2", " 12"})
    EXPECT_THROW(scene::parseSize(bad, "--size"), InputError) << bad;
  EXPECT_THROW(scene::parseSize("63x100", "--size", 64), InputError);
  EXPECT_NO_THROW(scene::parseSize("64x100", "--size", 64));
  try {
    scene::parseSize("12y12", "--size", 200, 4000);
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--size");
    EXPECT_NE(std::string(e.what()).find("200..4000"), std::string::npos) << e.what();
  }
}

TEST(SceneParse, ViewNamesFromTheTableBesideTheEnum) {
  EXPECT_EQ(choiceList(render::kNamedViewNames), "anterior|posterior|left|right|superior|inferior");
  EXPECT_EQ(parseName(render::kNamedViewNames, "front", "--view"), render::NamedView::Anterior);
  EXPECT_EQ(parseName(render::kNamedViewNames, "inferior", "--view"), render::NamedView::Inferior);
  EXPECT_STREQ(nameOf(render::kNamedViewNames, render::NamedView::Left), "left");
  try {
    parseName(render::kNamedViewNames, "front-left", "--view");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--view");
    EXPECT_NE(std::string(e.what()).find("expected anterior|posterior|left|right|superior|inferior, got 'front-left'"),
              std::string::npos)
        << e.what();
  }
}
