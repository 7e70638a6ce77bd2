// The renderer's speed-ups must not change the picture: levels of detail for distant views, the cached
// static background with only the characters' ground footprint redrawn, and FXAA over the characters; and
// the Fast quality preset for software rasterisers (quality.hpp) must keep what the picture shows.
#include <cstdio>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "dubravka/render/image_compare.hpp"
#include "dubravka/render/quality.hpp"
#include "dubravka/render/scene.hpp"
#include "render_test_support.hpp"

namespace dubravka::render {
namespace {

using test::dubravka;

// A frame of dubravka with the given options (its own renderer, so options differ from the shared one).
struct Shot {
  cv::Mat image;
  FrameStats stats;
};

Shot shoot(const RendererOptions& options, const CharacterPose& pose, Framing framing, cv::Size size = {320, 240},
           int frames = 1, Quality quality = Quality::Full) {
  test::pin_software_rendering();
  OffscreenRenderer off(size, options, quality);
  auto m = dubravka();
  int id = off.renderer().add_character(m);
  off.renderer().set_backdrop(kiosk_backdrop());
  off.renderer().set_camera(frame_character(*m, pose, framing, float(size.width) / float(size.height)));
  off.renderer().set_pose(id, pose);
  Shot s;
  for (int f = 0; f < frames; ++f) s.image = off.render();
  s.stats = off.renderer().last_stats();
  return s;
}

RendererOptions plain() {
  RendererOptions o;
  o.lod_pixel_error = 0.0f;
  o.cache_background = false;
  o.fxaa = false;
  return o;
}

TEST(RenderLod, LevelsAreCoarserAndKeepTheMorphingFace) {
  auto m = dubravka();
  std::size_t with_lods = 0;
  for (const Mesh& mesh : m->meshes)
    for (const Primitive& p : mesh.primitives) {
      std::set<std::uint32_t> moved;
      for (const MorphTarget& t : p.targets) moved.insert(t.vertices.begin(), t.vertices.end());
      std::size_t previous = p.indices.size();
      float error = 0.0f;
      std::size_t shadow_only = 0;
      for (const Lod& lod : p.lods) {
        EXPECT_LT(lod.indices.size(), previous) << mesh.name;
        if (lod.shadow_only && shadow_only == 0) error = 0.0f;  // the shadow levels' own chain
        EXPECT_GE(lod.error_m, error) << mesh.name;
        EXPECT_EQ(lod.indices.size() % 3, 0u);
        for (std::uint32_t v : lod.indices) ASSERT_LT(v, p.positions.size()) << mesh.name;
        // Every triangle that a morph target moves is still there, so visemes and action units look the same.
        std::size_t kept = 0, needed = 0;
        for (std::size_t i = 0; i < p.indices.size(); i += 3)
          needed += moved.count(p.indices[i]) || moved.count(p.indices[i + 1]) || moved.count(p.indices[i + 2]);
        for (std::size_t i = 0; i < lod.indices.size(); i += 3)
          kept += moved.count(lod.indices[i]) || moved.count(lod.indices[i + 1]) || moved.count(lod.indices[i + 2]);
        // ...except in the levels for the shadow map, which come last.
        if (lod.shadow_only) {
          ++shadow_only;
          if (needed > 0) {
            EXPECT_LT(kept, needed) << mesh.name;
          }
        } else {
          EXPECT_EQ(shadow_only, 0u) << mesh.name;
          EXPECT_EQ(kept, needed) << mesh.name;
        }
        previous = lod.indices.size();
        error = lod.error_m;
      }
      with_lods += !p.lods.empty();
    }
  EXPECT_GE(with_lods, 4u);  // body, teeth and hair at least
}

TEST(RenderLod, FullBodyDrawsFewerTrianglesAndLooksTheSame) {
  auto m = dubravka();
  CharacterPose pose = test::gesture_pose(*m);
  RendererOptions lod = plain();
  lod.lod_pixel_error = 0.5f;
  Shot full = shoot(plain(), pose, Framing::FullBody), coarse = shoot(lod, pose, Framing::FullBody);
  test::save("lod_full_detail", full.image);
  test::save("lod_coarse", coarse.image);
  EXPECT_LT(coarse.stats.triangles, full.stats.triangles * 2 / 3);
  EXPECT_LT(mean_abs_diff(full.image, coarse.image), 0.5);
  EXPECT_GT(ssim(full.image, coarse.image), 0.99);
  EXPECT_LT(max_tile_mad(full.image, coarse.image, 8), 5.0);
  // Up close the full mesh is drawn.
  RendererOptions close = plain();
  close.lod_pixel_error = 0.5f;
  Shot face_full = shoot(plain(), pose, Framing::Face), face_lod = shoot(close, pose, Framing::Face);
  EXPECT_EQ(face_lod.stats.triangles, face_full.stats.triangles);
}

TEST(RenderBackgroundCache, SameImageAsDrawingEverything) {
  auto m = dubravka();
  RendererOptions cached = plain();
  cached.cache_background = true;
  for (CharacterPose pose : {test::neutral_pose(*m), test::gesture_pose(*m)}) {
    Shot direct = shoot(plain(), pose, Framing::FullBody);
    Shot again = shoot(cached, pose, Framing::FullBody, {320, 240}, 3);
    cv::Mat diff;
    cv::absdiff(direct.image, again.image, diff);
    double worst = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_LE(worst, 1.0);
    EXPECT_EQ(again.stats.background_draws, 0);  // the third frame came from the cache
    EXPECT_GT(again.stats.ground_pixels, 0u);
    EXPECT_LT(again.stats.ground_pixels, std::size_t(320 * 240 / 2));
  }
}

TEST(RenderBackgroundCache, RedrawnWhenTheCameraOrLightChanges) {
  test::pin_software_rendering();
  OffscreenRenderer off({160, 120});
  auto m = dubravka();
  int id = off.renderer().add_character(m);
  CharacterPose pose = test::neutral_pose(*m);
  off.renderer().set_pose(id, pose);
  Camera cam = frame_character(*m, pose, Framing::FullBody, 160.0f / 120.0f);
  off.renderer().set_camera(cam);
  off.render();
  EXPECT_EQ(off.renderer().last_stats().background_draws, 1);
  off.render();
  EXPECT_EQ(off.renderer().last_stats().background_draws, 0);
  cam.position.x += 0.1f;
  off.renderer().set_camera(cam);
  off.render();
  EXPECT_EQ(off.renderer().last_stats().background_draws, 1);
  Lighting dim;
  dim.level = 0.5f;
  off.renderer().set_lighting(dim);
  off.render();
  EXPECT_EQ(off.renderer().last_stats().background_draws, 1);
  off.renderer().set_backdrop(kiosk_backdrop());
  off.render();
  EXPECT_EQ(off.renderer().last_stats().background_draws, 1);
}

TEST(RenderFxaa, SmoothsTheCharactersEdgesTowardsMultisampling) {
  auto m = dubravka();
  CharacterPose pose = test::gesture_pose(*m);
  RendererOptions fx = plain(), msaa = plain();
  fx.fxaa = true;
  msaa.msaa_samples = 4;
  Shot none = shoot(plain(), pose, Framing::UpperBody), smooth = shoot(fx, pose, Framing::UpperBody),
       ms = shoot(msaa, pose, Framing::UpperBody);
  test::save("fxaa_none", none.image);
  test::save("fxaa_on", smooth.image);
  test::save("fxaa_msaa4", ms.image);
  EXPECT_GT(smooth.stats.smoothed_pixels, 0u);
  EXPECT_GT(mean_abs_diff(none.image, smooth.image), 0.0);
  // Where multisampling changes the picture (the jagged edges), FXAA comes closer to it than no smoothing.
  cv::Mat jag, fx_off, none_off, mask;
  cv::absdiff(none.image, ms.image, none_off);
  cv::absdiff(smooth.image, ms.image, fx_off);
  cv::cvtColor(none_off, jag, cv::COLOR_BGR2GRAY);
  mask = jag > 12;
  ASSERT_GT(cv::countNonZero(mask), 50);
  double before = cv::mean(none_off, mask)[0] + cv::mean(none_off, mask)[1] + cv::mean(none_off, mask)[2];
  double after = cv::mean(fx_off, mask)[0] + cv::mean(fx_off, mask)[1] + cv::mean(fx_off, mask)[2];
  EXPECT_LT(after, 0.85 * before) << "edge error without smoothing " << before << ", with FXAA " << after;
}

}  // namespace
}  // namespace dubravka::render

namespace dubravka::render {
namespace {

// Drawn at half size and scaled up: the picture keeps its size and layout and is only softer.
TEST(RenderScale, HalfSizeSceneScaledUpLooksLikeTheFullOne) {
  auto m = dubravka();
  CharacterPose pose = test::gesture_pose(*m);
  RendererOptions half;
  half.render_scale = 0.5f;
  RendererOptions half_msaa = half;
  half_msaa.msaa_samples = 4;  // cannot resolve while scaling: drawn without it
  const cv::Size size(480, 360);
  Shot full = shoot(RendererOptions{}, pose, Framing::UpperBody, size);
  Shot scaled = shoot(half, pose, Framing::UpperBody, size, 2);
  Shot scaled_msaa = shoot(half_msaa, pose, Framing::UpperBody, size);
  test::save("scale_full", full.image);
  test::save("scale_half", scaled.image);
  ASSERT_EQ(scaled.image.size(), size);
  std::printf("half-size scene scaled up vs full: mean abs diff %.2f, SSIM %.3f\n", mean_abs_diff(full.image, scaled.image),
              ssim(full.image, scaled.image));
  EXPECT_EQ(scaled.stats.smoothed_pixels, 0u);  // no FXAA when scaled
  EXPECT_GT(full.stats.smoothed_pixels, 0u);
  EXPECT_GT(mean_abs_diff(full.image, scaled.image), 0.2);  // it did draw at the lower resolution
  EXPECT_LT(mean_abs_diff(full.image, scaled.image), 4.0);
  EXPECT_GT(ssim(full.image, scaled.image), 0.9);  // measured 0.945 (mean abs diff 2.5)
  EXPECT_LT(mean_abs_diff(scaled.image, scaled_msaa.image), 0.5);
}

TEST(RenderQuality, NamesAndSoftwareRasterizers) {
  EXPECT_EQ(parse_quality("auto"), Quality::Auto);
  EXPECT_EQ(parse_quality("Full"), Quality::Full);
  EXPECT_EQ(parse_quality("fast"), Quality::Fast);
  EXPECT_FALSE(parse_quality("best").has_value());
  EXPECT_FALSE(parse_quality("").has_value());
  for (auto q : {Quality::Auto, Quality::Full, Quality::Fast}) EXPECT_EQ(parse_quality(quality_name(q)), q);
  EXPECT_TRUE(is_software_rasterizer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(is_software_rasterizer("softpipe"));
  EXPECT_TRUE(is_software_rasterizer("Software Rasterizer"));
  EXPECT_FALSE(is_software_rasterizer("Mesa Intel(R) UHD Graphics 620 (KBL GT2)"));
  EXPECT_FALSE(is_software_rasterizer("NVIDIA GeForce RTX 3060/PCIe/SSE2"));
  EXPECT_FALSE(is_software_rasterizer(""));
  // Offscreen (a video), Auto is Full; anything unknown is Auto there too.
  EXPECT_EQ(offline_quality("auto"), Quality::Full);
  EXPECT_EQ(offline_quality("fast"), Quality::Fast);
  EXPECT_EQ(offline_quality("nonsense"), Quality::Full);
}

// Fast draws fewer triangles at half size and without the shadow map, yet the guide, her pose and the
// scene are where they were; Auto picks it on this machine's llvmpipe.
TEST(RenderQuality, FastKeepsThePictureWithFewerTrianglesAndNoShadowMap) {
  auto m = dubravka();
  CharacterPose pose = test::gesture_pose(*m);
  const cv::Size size(480, 360);
  Shot full = shoot(RendererOptions{}, pose, Framing::FullBody, size);
  Shot fast = shoot(RendererOptions{}, pose, Framing::FullBody, size, 1, Quality::Fast);
  RendererOptions no_shadow;
  no_shadow.shadow_map = false;
  Shot unshadowed = shoot(no_shadow, pose, Framing::FullBody, size);
  test::save("quality_full", full.image);
  test::save("quality_fast", fast.image);
  ASSERT_EQ(fast.image.size(), size);
  std::printf("fast vs full: mean abs diff %.2f, SSIM %.3f, triangles %zu vs %zu\n", mean_abs_diff(full.image, fast.image),
              ssim(full.image, fast.image), fast.stats.triangles, full.stats.triangles);
  EXPECT_LT(double(fast.stats.triangles), 0.6 * double(full.stats.triangles));  // no shadow pass, coarser levels
  EXPECT_EQ(fast.stats.smoothed_pixels, 0u);
  EXPECT_GT(mean_abs_diff(full.image, fast.image), 0.5);  // it is another picture...
  EXPECT_LT(mean_abs_diff(full.image, fast.image), 5.0);  // ...of the same scene
  EXPECT_GT(ssim(full.image, fast.image), 0.85);
  // Without the shadow map the shadow cast on the terrace is gone, and that is most of the difference.
  EXPECT_GT(mean_abs_diff(full.image, unshadowed.image), 0.5);
  EXPECT_LT(mean_abs_diff(unshadowed.image, fast.image), mean_abs_diff(full.image, fast.image));

  test::pin_software_rendering();
  OffscreenContext context;
  context.make_current();
  const bool software = current_context_is_software();
  EXPECT_TRUE(software) << context.renderer_name();  // the tests pin llvmpipe: it must be recognized as software
  EXPECT_EQ(resolve_quality(Quality::Auto), software ? Quality::Fast : Quality::Full) << context.renderer_name();
  EXPECT_EQ(resolve_quality(Quality::Full), Quality::Full);
  RendererOptions small;
  small.render_scale = 0.3f;  // Fast lowers what it is given, never raises it
  EXPECT_FLOAT_EQ(with_quality(small, Quality::Fast).render_scale, 0.3f);
  EXPECT_FALSE(with_quality(small, Quality::Fast).shadow_map);
  EXPECT_TRUE(with_quality(small, Quality::Full).shadow_map);
}

}  // namespace
}  // namespace dubravka::render
