#include "dubravka/render/image_compare.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace dubravka::render {

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) throw std::invalid_argument("mean_abs_diff: images differ in size or type");
  cv::Mat d;
  cv::absdiff(a, b, d);
  cv::Scalar s = cv::mean(d);
  double sum = 0;
  for (int c = 0; c < a.channels(); ++c) sum += s[c];
  return sum / a.channels();
}

double max_tile_mad(const cv::Mat& a, const cv::Mat& b, int tiles) {
  if (a.size() != b.size() || a.type() != b.type()) throw std::invalid_argument("max_tile_mad: images differ in size or type");
  tiles = std::max(tiles, 1);
  double worst = 0;
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx) {
      cv::Rect r(a.cols * tx / tiles, a.rows * ty / tiles, a.cols * (tx + 1) / tiles - a.cols * tx / tiles,
                 a.rows * (ty + 1) / tiles - a.rows * ty / tiles);
      if (r.area() > 0) worst = std::max(worst, mean_abs_diff(a(r), b(r)));
    }
  return worst;
}

double ssim(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size()) throw std::invalid_argument("ssim: images differ in size");
  auto gray = [](const cv::Mat& m) {
    cv::Mat g;
    if (m.channels() == 3) cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
    else if (m.channels() == 4) cv::cvtColor(m, g, cv::COLOR_BGRA2GRAY);
    else g = m;
    g.convertTo(g, CV_64F);
    return g;
  };
  cv::Mat x = gray(a), y = gray(b);
  const double c1 = 6.5025, c2 = 58.5225;  // (0.01*255)^2, (0.03*255)^2
  cv::Size k(11, 11);
  cv::Mat mx, my, sxx, syy, sxy;
  cv::GaussianBlur(x, mx, k, 1.5);
  cv::GaussianBlur(y, my, k, 1.5);
  cv::GaussianBlur(x.mul(x), sxx, k, 1.5);
  cv::GaussianBlur(y.mul(y), syy, k, 1.5);
  cv::GaussianBlur(x.mul(y), sxy, k, 1.5);
  cv::Mat mx2 = mx.mul(mx), my2 = my.mul(my), mxy = mx.mul(my);
  sxx -= mx2;
  syy -= my2;
  sxy -= mxy;
  cv::Mat num = (2 * mxy + c1).mul(2 * sxy + c2);
  cv::Mat den = (mx2 + my2 + c1).mul(sxx + syy + c2);
  cv::Mat map;
  cv::divide(num, den, map);
  return cv::mean(map)[0];
}

}  // namespace dubravka::render
