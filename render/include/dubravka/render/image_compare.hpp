#pragma once
// Tolerant image comparison for reference renders: mean absolute difference and SSIM.
#include <opencv2/core.hpp>

namespace dubravka::render {

// Mean absolute difference over all pixels and channels, in 8-bit levels (0..255). Sizes must match.
double mean_abs_diff(const cv::Mat& a, const cv::Mat& b);
// The largest mean absolute difference over a grid of tiles x tiles cells: sees a local change (the eyes
// turning) that the whole-image figures average away.
double max_tile_mad(const cv::Mat& a, const cv::Mat& b, int tiles = 4);
// Mean structural similarity (Gaussian window 11, sigma 1.5) on the luminance, 1 = identical.
double ssim(const cv::Mat& a, const cv::Mat& b);

}  // namespace dubravka::render
