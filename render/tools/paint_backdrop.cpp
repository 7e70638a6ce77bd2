// Paints the kiosk backdrop, a view of Dubrovnik's walled old town across the water from the west: sky, Srđ
// hill behind, the walls with Minčeta tower, roofs of terracotta, the bell tower and cathedral dome, Fort
// Lovrijenac on its rock to the left, and the sea. Deterministic (fixed seed); the project commits its output:
//   build/.../render/dubravka_paint_backdrop assets/backdrops/dubrovnik.jpg
// The renderer maps it as a panorama 110 degrees wide with the horizon at 62% of the height (scene.cpp).
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

constexpr int W = 4096, H = 2048;  // painted at twice the size, then reduced (anti-aliasing)
constexpr double kHorizon = 0.62;

cv::Scalar bgr(int r, int g, int b) { return cv::Scalar(b, g, r); }

cv::Scalar mix(const cv::Scalar& a, const cv::Scalar& b, double t) { return a * (1 - t) + b * t; }

double hash(double x) {
  double s = std::sin(x * 127.1) * 43758.5453;
  return s - std::floor(s);
}
double smooth_noise(double x) {
  double i = std::floor(x), f = x - i;
  double u = f * f * (3 - 2 * f);
  return hash(i) * (1 - u) + hash(i + 1) * u;
}
double fbm(double x) {
  double v = 0, a = 0.5;
  for (int o = 0; o < 5; ++o) {
    v += a * smooth_noise(x);
    x *= 2.03;
    a *= 0.5;
  }
  return v;
}

void poly(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c) {
  std::vector<std::vector<cv::Point>> p{pts};
  cv::fillPoly(img, p, c, cv::LINE_AA);
}

// A house: a wall and a hipped terracotta roof.
void house(cv::Mat& img, cv::RNG& rng, int x, int base, int w, int h) {
  cv::Scalar wall = mix(bgr(232, 214, 178), bgr(206, 178, 140), rng.uniform(0.0, 1.0));
  cv::rectangle(img, cv::Rect(x, base - h, w, h), wall, cv::FILLED);
  // Shadowed side.
  cv::rectangle(img, cv::Rect(x + w * 3 / 4, base - h, w / 4, h), wall * 0.82, cv::FILLED);
  // Windows: small dark green shutters in rows.
  for (int wy = base - h + h / 5; wy < base - h / 5; wy += std::max(h / 3, 10))
    for (int wx = x + w / 6; wx < x + w - w / 6; wx += std::max(w / 3, 10))
      cv::rectangle(img, cv::Rect(wx, wy, std::max(w / 12, 3), std::max(h / 8, 4)), bgr(70, 90, 70), cv::FILLED);
  cv::Scalar roof = mix(bgr(196, 82, 46), bgr(168, 70, 44), rng.uniform(0.0, 1.0));
  int rh = std::max(h / 3, 8);
  poly(img, {{x - 3, base - h}, {x + w + 3, base - h}, {x + w - w / 5, base - h - rh}, {x + w / 5, base - h - rh}}, roof);
  poly(img, {{x + w / 2, base - h}, {x + w + 3, base - h}, {x + w - w / 5, base - h - rh}}, roof * 0.8);
}

}  // namespace

int main(int argc, char** argv) {
  const char* out = argc > 1 ? argv[1] : "dubrovnik.jpg";
  cv::Mat img(H, W, CV_8UC3);
  cv::RNG rng(2010);
  int horizon = int(H * kHorizon);

  // Sky: deep blue overhead to a warm haze at the horizon.
  for (int y = 0; y < horizon; ++y) {
    double t = std::pow(double(y) / horizon, 1.4);
    img.row(y).setTo(mix(bgr(58, 112, 186), bgr(214, 226, 236), t));
  }
  // Clouds: soft, flat-bottomed.
  {
    cv::Mat clouds = cv::Mat::zeros(H, W, CV_8UC1);
    for (int i = 0; i < 26; ++i) {
      int cx = rng.uniform(0, W), cy = rng.uniform(H / 12, horizon * 2 / 3);
      int n = rng.uniform(3, 7);
      for (int k = 0; k < n; ++k)
        cv::ellipse(clouds, cv::Point(cx + rng.uniform(-180, 180), cy + rng.uniform(-30, 20)),
                    cv::Size(rng.uniform(80, 220), rng.uniform(22, 55)), 0, 0, 360, cv::Scalar(rng.uniform(90, 200)), cv::FILLED);
    }
    cv::GaussianBlur(clouds, clouds, cv::Size(0, 0), 28);
    for (int y = 0; y < horizon; ++y)
      for (int x = 0; x < W; ++x) {
        double a = clouds.at<uchar>(y, x) / 255.0 * 0.8;
        cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] * (1 - a) + 250 * a);
      }
  }

  // Srđ hill behind the town: a long ridge, hazy grey-green, scrub texture.
  std::vector<cv::Point> ridge;
  for (int x = 0; x <= W; x += 8) {
    double u = double(x) / W;
    double hill = 0.13 * std::exp(-std::pow((u - 0.62) / 0.33, 2)) + 0.05 * fbm(u * 9.0) + 0.02;
    ridge.emplace_back(x, horizon - int(hill * H));
  }
  ridge.emplace_back(W, horizon);
  ridge.emplace_back(0, horizon);
  poly(img, ridge, bgr(128, 146, 128));
  // Haze gradient on the hill towards its foot, scrub dots.
  for (int i = 0; i < 9000; ++i) {
    int x = rng.uniform(0, W), y = rng.uniform(horizon - int(0.2 * H), horizon);
    if (img.at<cv::Vec3b>(y, x) == cv::Vec3b(128, 146, 128))
      cv::circle(img, {x, y}, rng.uniform(2, 6), mix(bgr(96, 118, 92), bgr(150, 160, 140), rng.uniform(0.0, 1.0)), cv::FILLED, cv::LINE_AA);
  }
  // Fort Imperial on the top and the cable car's line.
  {
    int fx = int(W * 0.60), fy = ridge[std::size_t(fx / 8)].y;
    cv::rectangle(img, cv::Rect(fx - 40, fy - 26, 80, 30), bgr(190, 182, 160), cv::FILLED);
    cv::line(img, {fx - 60, fy - 2}, {int(W * 0.56), horizon - 70}, bgr(90, 90, 90), 2, cv::LINE_AA);
  }

  // The old town on its promontory, from x0 to x1: houses climbing the slope behind the walls.
  int x0 = int(W * 0.40), x1 = int(W * 0.93);
  int wall_top = horizon - 78;
  for (int row = 0; row < 4; ++row) {
    int base = wall_top - 6 - row * 34 + 28;
    for (int x = x0 + 40 + row * 30; x < x1 - 60 - row * 40;) {
      int w = rng.uniform(38, 70), h = rng.uniform(38, 62);
      house(img, rng, x, base - int(rng.uniform(0, 10)), w, h);
      x += w + rng.uniform(-8, 6);
    }
  }
  // Landmarks: the cathedral's dome, St. Blaise, the bell tower.
  {
    int cx = int(W * 0.74);
    cv::rectangle(img, cv::Rect(cx - 50, wall_top - 120, 100, 100), bgr(226, 208, 170), cv::FILLED);
    cv::ellipse(img, cv::Point(cx, wall_top - 120), cv::Size(44, 46), 0, 180, 360, bgr(150, 140, 120), cv::FILLED, cv::LINE_AA);
    cv::rectangle(img, cv::Rect(cx - 6, wall_top - 180, 12, 16), bgr(200, 190, 160), cv::FILLED);
    int bx = int(W * 0.63);
    cv::rectangle(img, cv::Rect(bx - 18, wall_top - 210, 36, 190), bgr(222, 204, 168), cv::FILLED);
    cv::rectangle(img, cv::Rect(bx + 8, wall_top - 210, 10, 190), bgr(190, 172, 140), cv::FILLED);
    poly(img, {{bx - 22, wall_top - 210}, {bx + 22, wall_top - 210}, {bx, wall_top - 262}}, bgr(120, 130, 120));
    cv::rectangle(img, cv::Rect(bx - 10, wall_top - 190, 20, 26), bgr(80, 70, 60), cv::FILLED);
    int sx = int(W * 0.69);
    cv::rectangle(img, cv::Rect(sx - 34, wall_top - 110, 68, 90), bgr(234, 220, 186), cv::FILLED);
    cv::ellipse(img, cv::Point(sx, wall_top - 110), cv::Size(26, 30), 0, 180, 360, bgr(160, 150, 130), cv::FILLED, cv::LINE_AA);
  }
  // The walls: a thick band of limestone with a walkway and crenellations, sloping down to the sea.
  std::vector<cv::Point> walls = {{x0 - 40, horizon + 6}, {x0, wall_top + 10}, {x1 - 80, wall_top}, {x1 + 30, wall_top + 30}, {x1 + 90, horizon + 6}};
  poly(img, walls, bgr(214, 198, 164));
  cv::line(img, {x0, wall_top + 10}, {x1 - 80, wall_top}, bgr(238, 226, 196), 6, cv::LINE_AA);
  for (int x = x0 + 10; x < x1 - 90; x += 26) {
    double t = double(x - x0) / (x1 - 80 - x0);
    int y = int(wall_top + 10 - 10 * t);
    cv::rectangle(img, cv::Rect(x, y - 12, 14, 13), bgr(220, 204, 170), cv::FILLED);
  }
  // Shading low on the wall and bastions.
  for (int i = 0; i < 6; ++i) {
    int bx = x0 + 60 + i * (x1 - x0 - 120) / 5;
    cv::rectangle(img, cv::Rect(bx - 34, wall_top + 4, 68, horizon - wall_top), bgr(200, 184, 150), cv::FILLED);
    cv::rectangle(img, cv::Rect(bx + 14, wall_top + 4, 20, horizon - wall_top), bgr(172, 156, 126), cv::FILLED);
  }
  // Minčeta: the round tower at the landward top corner, and Bokar on the seaward end.
  {
    int mx = int(W * 0.86);
    cv::rectangle(img, cv::Rect(mx - 70, wall_top - 150, 140, 170), bgr(212, 196, 160), cv::FILLED);
    cv::rectangle(img, cv::Rect(mx + 20, wall_top - 150, 50, 170), bgr(180, 164, 132), cv::FILLED);
    cv::rectangle(img, cv::Rect(mx - 48, wall_top - 200, 96, 52), bgr(222, 206, 170), cv::FILLED);
    for (int k = -44; k < 44; k += 20) cv::rectangle(img, cv::Rect(mx + k, wall_top - 216, 12, 18), bgr(222, 206, 170), cv::FILLED);
    int bx = x0 + 10;
    cv::ellipse(img, cv::Point(bx, wall_top + 20), cv::Size(60, 80), 0, 180, 360, bgr(206, 190, 156), cv::FILLED, cv::LINE_AA);
  }
  // Rocks at the waterline.
  for (int x = x0 - 80; x < x1 + 120; x += 14)
    cv::circle(img, {x, horizon + 2 + rng.uniform(-4, 4)}, rng.uniform(10, 22), mix(bgr(150, 140, 122), bgr(110, 104, 92), rng.uniform(0.0, 1.0)), cv::FILLED, cv::LINE_AA);

  // Fort Lovrijenac on its cliff, to the left across the bay.
  {
    int lx = int(W * 0.20);
    poly(img, {{lx - 210, horizon + 4}, {lx - 130, horizon - 120}, {lx + 120, horizon - 135}, {lx + 220, horizon + 4}}, bgr(150, 138, 116));
    for (int i = 0; i < 400; ++i) {
      int x = rng.uniform(lx - 200, lx + 210), y = rng.uniform(horizon - 130, horizon);
      cv::circle(img, {x, y}, rng.uniform(2, 5), mix(bgr(120, 112, 96), bgr(176, 164, 140), rng.uniform(0.0, 1.0)), cv::FILLED);
    }
    cv::rectangle(img, cv::Rect(lx - 110, horizon - 250, 230, 125), bgr(218, 202, 166), cv::FILLED);
    cv::rectangle(img, cv::Rect(lx + 60, horizon - 250, 60, 125), bgr(184, 168, 136), cv::FILLED);
    for (int k = -106; k < 116; k += 22) cv::rectangle(img, cv::Rect(lx + k, horizon - 266, 13, 18), bgr(218, 202, 166), cv::FILLED);
    for (int k = -80; k < 60; k += 40) cv::rectangle(img, cv::Rect(lx + k, horizon - 215, 8, 16), bgr(70, 62, 54), cv::FILLED);
    // Pines on the shore between.
    for (int i = 0; i < 40; ++i) {
      int x = rng.uniform(lx + 230, x0 - 90), y = horizon - rng.uniform(0, 30);
      cv::ellipse(img, {x, y}, cv::Size(rng.uniform(20, 40), rng.uniform(14, 26)), 0, 0, 360, bgr(58, 84, 54), cv::FILLED, cv::LINE_AA);
    }
  }
  // A distant headland and islands to the far left and right at the horizon.
  poly(img, {{0, horizon + 2}, {0, horizon - 40}, {int(W * 0.08), horizon - 22}, {int(W * 0.12), horizon + 2}}, bgr(120, 140, 140));
  cv::ellipse(img, cv::Point(int(W * 0.985), horizon), cv::Size(160, 26), 0, 180, 360, bgr(112, 132, 120), cv::FILLED, cv::LINE_AA);

  // The sea: reflections of what stands on the horizon, then the Adriatic's blues, sparkle towards the sun.
  cv::Mat above = img(cv::Rect(0, horizon - 300, W, 300)).clone();
  cv::flip(above, above, 0);
  cv::GaussianBlur(above, above, cv::Size(0, 0), 6, 18);
  for (int y = horizon; y < H; ++y) {
    double t = double(y - horizon) / (H - horizon);
    cv::Scalar sea = mix(bgr(64, 128, 150), bgr(16, 64, 104), std::pow(t, 0.6));
    for (int x = 0; x < W; ++x) {
      cv::Vec3b& p = img.at<cv::Vec3b>(y, x);
      double r = 0;
      if (y - horizon < 300) {
        r = 0.45 * (1.0 - double(y - horizon) / 300.0);
        const cv::Vec3b& q = above.at<cv::Vec3b>(y - horizon, x);
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(sea[c] * (1 - r) + q[c] * r * 0.85);
      } else {
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(sea[c]);
      }
    }
  }
  for (int i = 0; i < 1600; ++i) {
    int y = horizon + int(std::pow(rng.uniform(0.0, 1.0), 1.6) * (H - horizon));
    int x = rng.uniform(0, W);
    int len = int(6 + 40 * double(y - horizon) / (H - horizon));
    double bright = rng.uniform(0.0, 1.0);
    cv::line(img, {x, y}, {x + len, y}, bright > 0.85 ? bgr(150, 190, 205) : bgr(40, 96, 132), 1 + (y - horizon) / 300, cv::LINE_AA);
  }
  // A boat and its wake.
  cv::ellipse(img, cv::Point(int(W * 0.33), horizon + 60), cv::Size(36, 8), 0, 0, 180, bgr(240, 240, 236), cv::FILLED, cv::LINE_AA);
  cv::line(img, {int(W * 0.33) - 30, horizon + 66}, {int(W * 0.33) - 200, horizon + 72}, bgr(180, 210, 220), 3, cv::LINE_AA);

  // Painterly softening, then reduce.
  cv::Mat soft;
  cv::GaussianBlur(img, soft, cv::Size(0, 0), 1.2);
  cv::Mat small;
  cv::resize(soft, small, cv::Size(W / 2, H / 2), 0, 0, cv::INTER_AREA);
  if (!cv::imwrite(out, small, {cv::IMWRITE_JPEG_QUALITY, 88})) {
    std::fprintf(stderr, "cannot write %s\n", out);
    return 1;
  }
  std::printf("wrote %s (%dx%d)\n", out, small.cols, small.rows);
  return 0;
}
