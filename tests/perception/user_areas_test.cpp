#include <gtest/gtest.h>

#include "dubravka/perception/user_areas.hpp"

using namespace dubravka;
using namespace dubravka::perception;

TEST(UserAreas, HalvesByDefault) {
  auto a = parse_areas("", 640, 480);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].name, "left");
  EXPECT_EQ(a[0].rect, (Rect{0, 0, 320, 480}));
  EXPECT_EQ(a[1].rect, (Rect{320, 0, 320, 480}));
  EXPECT_EQ(parse_areas("halves", 321, 240)[1].rect, (Rect{160, 0, 161, 240}));
}

TEST(UserAreas, PixelsPercentagesAndJson) {
  auto a = parse_areas(" left = 0,0,300,480 ; right=340, 0, 300, 480 ;", 640, 480);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1].rect, (Rect{340, 0, 300, 480}));
  auto p = parse_areas("left=0%,10%,50%,90%;right=50%,10%,50%,90%", 640, 480);
  EXPECT_EQ(p[0].rect, (Rect{0, 48, 320, 432}));
  auto j = parse_areas(R"({"left": [0, 0, 160, 240], "right": [160, 0, 160, 240]})", 320, 240);
  EXPECT_EQ(j[1].rect, (Rect{160, 0, 160, 240}));
  EXPECT_EQ(parse_areas(format_areas(a), 640, 480)[0].rect, a[0].rect);
  auto colon = parse_areas("only:10,10,100,100", 640, 480);
  EXPECT_EQ(colon[0].name, "only");
}

TEST(UserAreas, ErrorsSayWhatIsWrong) {
  auto message = [](const char* text, int w = 640, int h = 480) {
    try {
      parse_areas(text, w, h);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("left=0,0,700,480").find("not inside the 640x480 frame"), std::string::npos);
  EXPECT_NE(message("left=0,0,100").find("expected 4 numbers"), std::string::npos);
  EXPECT_NE(message("left=0,0,x,100").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(message("left=0,0,10.5,100").find("whole number"), std::string::npos);
  EXPECT_NE(message("left=0,0,0,100").find("empty"), std::string::npos);
  EXPECT_NE(message("left=0,0,10,10;left=20,0,10,10").find("twice"), std::string::npos);
  EXPECT_NE(message("le ft=0,0,10,10").find("area name"), std::string::npos);
  EXPECT_NE(message("0,0,10,10").find("expected name="), std::string::npos);
  EXPECT_NE(message("left=0%,0%,150%,100%").find("0%..100%"), std::string::npos);
  EXPECT_NE(message("{\"left\": [0, 0, 10]}").find("[x, y, width, height]"), std::string::npos);
  EXPECT_NE(message("{\"left\": [0, 0, 10, 1.5]}").find("whole number"), std::string::npos);
  EXPECT_NE(message("{bad json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("left=0%,0%,50%,100%", 0, 0).find("frame size"), std::string::npos);
  EXPECT_NE(message(";;").find("no user area"), std::string::npos);
  EXPECT_NE(message("halves", 1, 1).find("empty"), std::string::npos);  // found by fuzz_user_areas
}
