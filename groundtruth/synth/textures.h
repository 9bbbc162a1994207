#pragma once

// Private to the synth library (.cc files only): procedural texture painting
// on OpenCV images. Every function is deterministic given its Rng.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "groundtruth/synth/scene.h"

namespace vl::synth::tex {

using Rng = std::mt19937_64;

double Uniform(Rng& rng, double lo, double hi);
int UniformInt(Rng& rng, int lo, int hi);  // Inclusive.

// Sum of `octaves` smooth random fields, the first with features of about
// `cell_px` texels, each next one half the size and `persistence` times the
// amplitude; CV_32F, roughly in [-1, 1].
cv::Mat FractalNoise(cv::Size size, double cell_px, int octaves,
                     double persistence, Rng& rng);
// image *= 1 + amount * noise (per texel, all channels), optionally with a
// separate weaker noise per channel for colour variation.
void Modulate(cv::Mat& bgr, const cv::Mat& noise, double amount);
// Adds multi-scale stains, grain and colour variation: the common finish.
void Weather(cv::Mat& bgr, double texels_per_m, double dirt, Rng& rng);

std::string RandomText(Rng& rng, int length);
// Glyph-like text of the given cap height (texels) at `org` (baseline left).
void DrawText(cv::Mat& bgr, const std::string& text, cv::Point org,
              double height, const cv::Scalar& color, Rng& rng);
// Random filled and outlined circles, rectangles, polygons and lines in `box`.
void DrawShapes(cv::Mat& bgr, const cv::Rect& box, int count, Rng& rng);
cv::Scalar RandomColor(Rng& rng, double lo = 20, double hi = 235);

// Textures of `w` x `h` texels at `texels_per_m`.
cv::Mat Poster(int w, int h, Rng& rng);
cv::Mat Asphalt(int w, int h, double texels_per_m, Rng& rng);
cv::Mat Sidewalk(int w, int h, double texels_per_m, bool curb_at_top, Rng& rng);
cv::Mat Plaster(int w, int h, double texels_per_m, const cv::Scalar& base,
                Rng& rng);
cv::Mat Metal(int w, int h, double texels_per_m, Rng& rng);
cv::Mat WoodPlanks(int w, int h, double texels_per_m, double plank_m,
                   bool along_x, Rng& rng);
cv::Mat Books(int w, int h, double texels_per_m, Rng& rng);
cv::Mat CeilingTiles(int w, int h, double texels_per_m, Rng& rng);
cv::Mat Chalkboard(int w, int h, double texels_per_m, Rng& rng);
cv::Mat VanSide(int w, int h, double texels_per_m, Rng& rng);
// White disc of radius w/6 centred on a black square with a thin white ring.
cv::Mat Marker(int size);

// A building front: windows per floor, a shop front with door, display and
// sign on the ground floor; brick style for the repetitive stretch. `door`
// is the door rectangle in texels (chosen by the layout).
cv::Mat Facade(int w, int h, double texels_per_m, bool brick,
               const cv::Rect& door, Rng& rng);
// An indoor wall: paint above a wooden wainscot, with an optional door.
cv::Mat CafeWall(int w, int h, double texels_per_m, const cv::Rect* door,
                 Rng& rng);

// Mip-maps an 8-bit BGR image.
Texture MakeTexture(const cv::Mat& bgr);

}  // namespace vl::synth::tex
