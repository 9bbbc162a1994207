#include "groundtruth/synth/textures.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vl::synth::tex {
namespace {

cv::RNG CvRng(Rng& rng) { return cv::RNG(rng()); }

int Px(double metres, double texels_per_m) {
  return static_cast<int>(std::lround(metres * texels_per_m));
}

cv::Scalar Jitter(const cv::Scalar& c, double amount, Rng& rng) {
  cv::Scalar out;
  const double common = Uniform(rng, -amount, amount);
  for (int i = 0; i < 3; ++i) {
    out[i] =
        std::clamp(c[i] * (1.0 + common + Uniform(rng, -amount, amount) * 0.3),
                   0.0, 255.0);
  }
  return out;
}

// A window: frame, glass with a reflection gradient, curtains or shapes
// behind, mullions and a sill.
void DrawWindow(cv::Mat& img, const cv::Rect& r, double tpm, Rng& rng) {
  const cv::Rect bounds(0, 0, img.cols, img.rows);
  if ((r & bounds) != r) return;
  const cv::Scalar frame = Jitter(cv::Scalar(225, 225, 220), 0.1, rng);
  const int f = std::max(2, Px(0.06, tpm));
  cv::rectangle(img, r, frame, cv::FILLED);
  const cv::Rect glass(r.x + f, r.y + f, r.width - 2 * f, r.height - 2 * f);
  if (glass.width <= 2 || glass.height <= 2) return;
  cv::Mat g = img(glass);
  const cv::Scalar dark = Jitter(cv::Scalar(70, 55, 45), 0.3, rng);
  g.setTo(dark);
  // Interior content: curtains (vertical stripes), lamps or shapes.
  const int kind = UniformInt(rng, 0, 2);
  if (kind == 0) {
    const cv::Scalar curtain = RandomColor(rng, 60, 200);
    const int cw = static_cast<int>(glass.width * Uniform(rng, 0.2, 0.45));
    cv::rectangle(g, cv::Rect(0, 0, cw, glass.height), curtain, cv::FILLED);
    cv::rectangle(g, cv::Rect(glass.width - cw, 0, cw, glass.height),
                  Jitter(curtain, 0.1, rng), cv::FILLED);
    for (int x = 0; x < glass.width; x += std::max(2, Px(0.05, tpm))) {
      if (x < cw || x > glass.width - cw) {
        cv::line(g, {x, 0}, {x, glass.height}, curtain * 0.7, 1, cv::LINE_AA);
      }
    }
  } else if (kind == 1) {
    DrawShapes(g, cv::Rect(0, 0, glass.width, glass.height), 4, rng);
    g *= 0.45;
  } else {
    cv::circle(
        g,
        {UniformInt(rng, 0, glass.width), UniformInt(rng, 0, glass.height / 3)},
        std::max(2, Px(0.1, tpm)), cv::Scalar(150, 210, 240), cv::FILLED,
        cv::LINE_AA);
  }
  // Sky reflection: a diagonal brightening.
  cv::Mat grad(g.size(), CV_32F);
  const double slope = Uniform(rng, 0.3, 1.2);
  for (int y = 0; y < g.rows; ++y) {
    float* row = grad.ptr<float>(y);
    for (int x = 0; x < g.cols; ++x) {
      const double s = (x + slope * y) / (g.cols + slope * g.rows);
      row[x] =
          static_cast<float>(0.35 * std::max(0.0, std::sin(s * 6.0 + 1.0)));
    }
  }
  cv::Mat g3;
  g.convertTo(g3, CV_32FC3);
  std::vector<cv::Mat> ch;
  cv::split(g3, ch);
  for (auto& c : ch) c = c + grad * 200.0f;
  cv::merge(ch, g3);
  g3.convertTo(g, CV_8UC3);
  // Mullions.
  if (UniformInt(rng, 0, 1) == 1) {
    const int mx = glass.width / 2;
    cv::line(g, {mx, 0}, {mx, glass.height}, frame, std::max(1, f / 2));
  }
  if (UniformInt(rng, 0, 1) == 1) {
    const int my = glass.height / UniformInt(rng, 2, 3);
    cv::line(g, {0, my}, {glass.width, my}, frame, std::max(1, f / 2));
  }
  // Sill.
  cv::rectangle(
      img, cv::Rect(r.x - f, r.y + r.height, r.width + 2 * f, std::max(2, f)),
      frame * 0.85, cv::FILLED);
}

// A door with panels, a handle and a frame.
void DrawDoor(cv::Mat& img, const cv::Rect& r, double tpm, Rng& rng) {
  const cv::Scalar color = RandomColor(rng, 30, 170);
  cv::rectangle(img, r, color, cv::FILLED);
  const int f = std::max(2, Px(0.05, tpm));
  cv::rectangle(img, r, color * 0.5, f);
  const int panels = UniformInt(rng, 1, 3);
  for (int i = 0; i < panels; ++i) {
    const int ph = (r.height - 2 * f) / panels;
    const cv::Rect p(r.x + 3 * f, r.y + f + i * ph + 2 * f, r.width - 6 * f,
                     ph - 4 * f);
    if (p.width > 0 && p.height > 0) {
      cv::rectangle(img, p,
                    (i == 0 && UniformInt(rng, 0, 1)) ? cv::Scalar(60, 50, 40)
                                                      : color * 0.8,
                    cv::FILLED);
      cv::rectangle(img, p, color * 1.2, std::max(1, f / 2));
    }
  }
  cv::circle(img, {r.x + r.width - 4 * f, r.y + r.height / 2}, std::max(2, f),
             cv::Scalar(40, 170, 200), cv::FILLED, cv::LINE_AA);
  // House number plate.
  const cv::Rect plate(r.x + r.width + f, r.y + r.height / 4, Px(0.18, tpm),
                       Px(0.14, tpm));
  if ((plate & cv::Rect(0, 0, img.cols, img.rows)) == plate) {
    cv::rectangle(img, plate, cv::Scalar(230, 230, 230), cv::FILLED);
    DrawText(img, std::to_string(UniformInt(rng, 1, 999)),
             {plate.x + 2, plate.y + plate.height - 3}, plate.height * 0.6,
             cv::Scalar(30, 30, 30), rng);
  }
}

// Small urban clutter over a wall: plaques with text, stickers, pipes,
// vents, cracks and patches; `per_m2` items per square metre.
void DrawClutter(cv::Mat& img, double tpm, double per_m2, Rng& rng) {
  const int w = img.cols, h = img.rows;
  const int count = static_cast<int>(w * h / (tpm * tpm) * per_m2);
  for (int i = 0; i < count; ++i) {
    const cv::Point p(UniformInt(rng, 0, w - 1), UniformInt(rng, 0, h - 1));
    switch (UniformInt(rng, 0, 6)) {
      case 0: {  // A plaque or small sign.
        const cv::Size sz(Px(Uniform(rng, 0.15, 0.5), tpm),
                          Px(Uniform(rng, 0.08, 0.3), tpm));
        const cv::Rect r(p, sz);
        const cv::Scalar bg = RandomColor(rng);
        cv::rectangle(img, r, bg, cv::FILLED);
        cv::rectangle(img, r, bg * 0.5, std::max(1, Px(0.008, tpm)));
        DrawText(img, RandomText(rng, UniformInt(rng, 2, 6)),
                 {r.x + sz.width / 10, r.y + sz.height * 2 / 3},
                 sz.height * 0.4, RandomColor(rng, 0, 255), rng);
        break;
      }
      case 1: {  // Stickers.
        const int r = Px(Uniform(rng, 0.03, 0.08), tpm);
        cv::circle(img, p, r, RandomColor(rng), cv::FILLED, cv::LINE_AA);
        DrawShapes(img, cv::Rect(p.x - r, p.y - r, 2 * r, 2 * r), 2, rng);
        break;
      }
      case 2: {  // A vent or a grille.
        const cv::Rect r(p, cv::Size(Px(Uniform(rng, 0.2, 0.6), tpm),
                                     Px(Uniform(rng, 0.15, 0.4), tpm)));
        cv::rectangle(img, r, cv::Scalar::all(Uniform(rng, 60, 200)),
                      cv::FILLED);
        for (int y = r.y; y < r.y + r.height; y += std::max(3, Px(0.03, tpm))) {
          cv::line(img, {r.x, y}, {r.x + r.width, y}, cv::Scalar::all(40), 1);
        }
        break;
      }
      case 3: {  // A crack.
        cv::Point q = p;
        for (int k = 0; k < UniformInt(rng, 3, 8); ++k) {
          const cv::Point n = q + cv::Point(Px(Uniform(rng, -0.1, 0.1), tpm),
                                            Px(Uniform(rng, 0.0, 0.12), tpm));
          cv::line(img, q, n, cv::Scalar::all(50), 1, cv::LINE_AA);
          q = n;
        }
        break;
      }
      case 4: {  // A patch of repaired or stained plaster.
        const cv::Size ax(Px(Uniform(rng, 0.05, 0.3), tpm),
                          Px(Uniform(rng, 0.05, 0.2), tpm));
        const cv::Vec3b base = img.at<cv::Vec3b>(p);
        const double k = Uniform(rng, 0.6, 1.3);
        cv::ellipse(img, p, ax, Uniform(rng, 0, 180), 0, 360,
                    cv::Scalar(base[0] * k, base[1] * k, base[2] * k),
                    cv::FILLED, cv::LINE_AA);
        break;
      }
      case 5:  // A tag.
        DrawText(img, RandomText(rng, UniformInt(rng, 2, 5)), p,
                 Px(Uniform(rng, 0.05, 0.2), tpm), RandomColor(rng, 0, 255),
                 rng);
        break;
      default: {  // A bolt row or bracket.
        for (int k = 0; k < UniformInt(rng, 2, 5); ++k) {
          cv::circle(img, p + cv::Point(k * Px(0.08, tpm), 0),
                     std::max(1, Px(0.012, tpm)), cv::Scalar::all(30),
                     cv::FILLED, cv::LINE_AA);
        }
      }
    }
  }
}

}  // namespace

double Uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

int UniformInt(Rng& rng, int lo, int hi) {
  return lo + static_cast<int>(rng() % static_cast<uint64_t>(hi - lo + 1));
}

cv::Scalar RandomColor(Rng& rng, double lo, double hi) {
  return cv::Scalar(Uniform(rng, lo, hi), Uniform(rng, lo, hi),
                    Uniform(rng, lo, hi));
}

cv::Mat FractalNoise(cv::Size size, double cell_px, int octaves,
                     double persistence, Rng& rng) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  cv::RNG cv_rng = CvRng(rng);
  double amp = 1.0, total = 0.0;
  for (int o = 0; o < octaves; ++o, cell_px *= 0.5, amp *= persistence) {
    const double cell = std::max(1.0, cell_px);
    const int gw =
        std::max(2, static_cast<int>(std::ceil(size.width / cell)) + 1);
    const int gh =
        std::max(2, static_cast<int>(std::ceil(size.height / cell)) + 1);
    cv::Mat grid(gh, gw, CV_32F);
    cv_rng.fill(grid, cv::RNG::UNIFORM, -1.0, 1.0);
    cv::Mat up;
    if (cell <= 1.0) {
      up = grid(cv::Rect(0, 0, size.width, size.height)).clone();
    } else {
      cv::resize(
          grid, up,
          cv::Size(static_cast<int>(gw * cell), static_cast<int>(gh * cell)), 0,
          0, cv::INTER_CUBIC);
      up = up(cv::Rect(0, 0, size.width, size.height));
    }
    cv::scaleAdd(up, amp, sum, sum);
    total += amp;
    if (cell <= 1.0) break;
  }
  return sum * (1.5 / total);
}

void Modulate(cv::Mat& bgr, const cv::Mat& noise, double amount) {
  cv::Mat f;
  bgr.convertTo(f, CV_32FC3);
  cv::Mat m = 1.0f + noise * static_cast<float>(amount);
  cv::Mat m3;
  cv::merge(std::vector<cv::Mat>{m, m, m}, m3);
  cv::multiply(f, m3, f);
  f.convertTo(bgr, CV_8UC3);
}

void Weather(cv::Mat& bgr, double tpm, double dirt, Rng& rng) {
  const cv::Size size = bgr.size();
  // Large stains, mid-scale blotches, fine grain.
  cv::Mat stains = FractalNoise(size, 2.0 * tpm, 5, 0.55, rng);
  Modulate(bgr, stains, 0.25 * dirt);
  cv::Mat blotches = FractalNoise(size, 0.25 * tpm, 3, 0.6, rng);
  Modulate(bgr, blotches, 0.12 * dirt);
  cv::Mat grain(size, CV_32F);
  cv::RNG cv_rng = CvRng(rng);
  cv_rng.fill(grain, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::Mat fine = FractalNoise(size, 0.08 * tpm, 4, 0.7, rng);
  Modulate(bgr, grain * 0.5 + fine * 0.5, 0.12);
  // Colour variation.
  std::vector<cv::Mat> ch;
  cv::split(bgr, ch);
  for (auto& c : ch) {
    cv::Mat n = FractalNoise(size, 1.0 * tpm, 2, 0.5, rng);
    cv::Mat f;
    c.convertTo(f, CV_32F);
    f = f.mul(1.0f + n * 0.03f);
    f.convertTo(c, CV_8U);
  }
  cv::merge(ch, bgr);
}

std::string RandomText(Rng& rng, int length) {
  static const char kChars[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789abcdefghijkmnopqrstuvwxyz&%$#@";
  std::string s;
  for (int i = 0; i < length; ++i) {
    if (i > 0 && UniformInt(rng, 0, 6) == 0) {
      s += ' ';
    } else {
      s += kChars[UniformInt(rng, 0, sizeof(kChars) - 2)];
    }
  }
  return s;
}

void DrawText(cv::Mat& bgr, const std::string& text, cv::Point org,
              double height, const cv::Scalar& color, Rng& rng) {
  static const int kFonts[] = {
      cv::FONT_HERSHEY_SIMPLEX,        cv::FONT_HERSHEY_DUPLEX,
      cv::FONT_HERSHEY_COMPLEX,        cv::FONT_HERSHEY_TRIPLEX,
      cv::FONT_HERSHEY_SCRIPT_SIMPLEX, cv::FONT_HERSHEY_PLAIN};
  const int font = kFonts[UniformInt(rng, 0, 5)] |
                   (UniformInt(rng, 0, 3) == 0 ? cv::FONT_ITALIC : 0);
  int baseline = 0;
  const cv::Size unit = cv::getTextSize("H", font, 1.0, 1, &baseline);
  const double scale = height / std::max(1, unit.height);
  const int thickness =
      std::max(1, static_cast<int>(scale * Uniform(rng, 1.0, 3.0)));
  cv::putText(bgr, text, org, font, scale, color, thickness, cv::LINE_AA);
}

void DrawShapes(cv::Mat& bgr, const cv::Rect& unclipped, int count, Rng& rng) {
  const cv::Rect box = unclipped & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (box.width < 4 || box.height < 4) return;
  cv::Mat roi = bgr(box);
  const int s = std::min(box.width, box.height);
  for (int i = 0; i < count; ++i) {
    const cv::Scalar c = RandomColor(rng, 0, 255);
    const cv::Point p(UniformInt(rng, 0, box.width - 1),
                      UniformInt(rng, 0, box.height - 1));
    const int r = std::max(2, static_cast<int>(s * Uniform(rng, 0.03, 0.3)));
    const int thick =
        UniformInt(rng, 0, 2) == 0 ? cv::FILLED : std::max(1, r / 8);
    switch (UniformInt(rng, 0, 4)) {
      case 0:
        cv::circle(roi, p, r, c, thick, cv::LINE_AA);
        break;
      case 1:
        cv::rectangle(
            roi, p,
            p + cv::Point(UniformInt(rng, -r, r), UniformInt(rng, -r, r)), c,
            thick, cv::LINE_AA);
        break;
      case 2: {
        std::vector<cv::Point> poly;
        const int n = UniformInt(rng, 3, 7);
        for (int k = 0; k < n; ++k) {
          poly.push_back(
              p + cv::Point(UniformInt(rng, -r, r), UniformInt(rng, -r, r)));
        }
        cv::fillPoly(roi, std::vector<std::vector<cv::Point>>{poly}, c,
                     cv::LINE_AA);
        break;
      }
      case 3:
        cv::line(roi, p,
                 p + cv::Point(UniformInt(rng, -2 * r, 2 * r),
                               UniformInt(rng, -2 * r, 2 * r)),
                 c, std::max(1, r / 6), cv::LINE_AA);
        break;
      default:
        cv::ellipse(roi, p, cv::Size(r, std::max(1, r / 2)),
                    Uniform(rng, 0, 180), 0, Uniform(rng, 90, 360), c, thick,
                    cv::LINE_AA);
    }
  }
}

cv::Mat Poster(int w, int h, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, RandomColor(rng, 30, 240));
  // Background gradient band, shapes, a "photo", a title and body text.
  cv::rectangle(img,
                cv::Rect(0, static_cast<int>(h * Uniform(rng, 0.3, 0.7)), w, h),
                RandomColor(rng, 20, 240), cv::FILLED);
  DrawShapes(img, cv::Rect(0, 0, w, h), UniformInt(rng, 8, 20), rng);
  const cv::Rect photo(w / 8, h / 4, w * 3 / 4, h / 3);
  cv::Mat p = img(photo);
  cv::Mat n = FractalNoise(photo.size(), photo.width / 3.0, 6, 0.6, rng);
  cv::Mat n8;
  n.convertTo(n8, CV_8U, 90, 128);
  cv::Mat tint(photo.size(), CV_8UC3, RandomColor(rng, 60, 255));
  cv::Mat n3;
  cv::merge(std::vector<cv::Mat>{n8, n8, n8}, n3);
  cv::multiply(n3, tint, p, 1.0 / 255);
  DrawShapes(img, photo, UniformInt(rng, 3, 8), rng);
  const cv::Scalar ink = RandomColor(rng, 0, 255);
  DrawText(img, RandomText(rng, UniformInt(rng, 4, 9)), {w / 20, h / 6},
           h * 0.09, ink, rng);
  const int lines = UniformInt(rng, 2, 6);
  for (int i = 0; i < lines; ++i) {
    DrawText(
        img, RandomText(rng, UniformInt(rng, 8, 20)),
        {w / 16, static_cast<int>(h * (0.66 + 0.3 * (i + 1) / (lines + 1)))},
        h * 0.025, ink * 0.6, rng);
  }
  cv::rectangle(img, cv::Rect(0, 0, w, h), cv::Scalar(240, 240, 240),
                std::max(2, w / 60));
  return img;
}

cv::Mat Asphalt(int w, int h, double tpm, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(82, 84, 86));
  cv::RNG cv_rng = CvRng(rng);
  // Aggregate: dense light and dark specks.
  cv::Mat speck(h, w, CV_32F);
  cv_rng.fill(speck, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(speck, speck, cv::Size(0, 0), 0.012 * tpm);
  cv::normalize(speck, speck, -1, 1, cv::NORM_MINMAX);
  Modulate(img, speck, 0.45);
  // Patches of repair and tar lines.
  const int patches = static_cast<int>(w * h / (tpm * tpm) / 25.0);
  for (int i = 0; i < patches; ++i) {
    const cv::Point p(UniformInt(rng, 0, w - 1), UniformInt(rng, 0, h - 1));
    const cv::Size s(Px(Uniform(rng, 0.3, 2.0), tpm),
                     Px(Uniform(rng, 0.3, 1.5), tpm));
    cv::ellipse(img, p, s, Uniform(rng, 0, 180), 0, 360,
                cv::Scalar::all(Uniform(rng, 50, 110)), cv::FILLED,
                cv::LINE_AA);
  }
  for (int i = 0; i < patches * 2; ++i) {
    cv::Point p(UniformInt(rng, 0, w - 1), UniformInt(rng, 0, h - 1));
    for (int k = 0; k < 6; ++k) {
      const cv::Point q = p + cv::Point(Px(Uniform(rng, -0.5, 0.5), tpm),
                                        Px(Uniform(rng, -0.5, 0.5), tpm));
      cv::line(img, p, q, cv::Scalar::all(35), std::max(1, Px(0.01, tpm)),
               cv::LINE_AA);
      p = q;
    }
  }
  // Lane markings: dashed centre line, solid edge lines.
  const int lw = Px(0.12, tpm);
  const cv::Scalar paint(215, 225, 230);
  for (int x = 0; x < w; x += Px(6.0, tpm)) {
    cv::rectangle(img, cv::Rect(x, h / 2 - lw / 2, Px(3.0, tpm), lw), paint,
                  cv::FILLED);
  }
  cv::rectangle(img, cv::Rect(0, Px(0.25, tpm), w, lw), paint, cv::FILLED);
  cv::rectangle(img, cv::Rect(0, h - Px(0.25, tpm) - lw, w, lw), paint,
                cv::FILLED);
  // Manholes.
  for (int x = Px(Uniform(rng, 3, 12), tpm); x < w;
       x += Px(Uniform(rng, 12, 25), tpm)) {
    const cv::Point c(x, UniformInt(rng, h / 5, h * 4 / 5));
    cv::circle(img, c, Px(0.35, tpm), cv::Scalar::all(55), cv::FILLED,
               cv::LINE_AA);
    for (int k = -3; k <= 3; ++k) {
      cv::line(img, c + cv::Point(-Px(0.3, tpm), k * Px(0.08, tpm)),
               c + cv::Point(Px(0.3, tpm), k * Px(0.08, tpm)),
               cv::Scalar::all(95), std::max(1, Px(0.02, tpm)));
    }
  }
  Weather(img, tpm, 1.0, rng);
  return img;
}

cv::Mat Sidewalk(int w, int h, double tpm, bool curb_at_top, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(150, 155, 160));
  const double tile = Uniform(rng, 0.4, 0.7);
  const int t = Px(tile, tpm);
  for (int y = 0; y < h; y += t) {
    for (int x = 0; x < w; x += t) {
      const double b = Uniform(rng, 0.85, 1.12);
      cv::rectangle(img, cv::Rect(x, y, t, t),
                    cv::Scalar(150 * b, 155 * b, 162 * b), cv::FILLED);
      if (UniformInt(rng, 0, 7) == 0) {  // A crack.
        cv::Point p(x + UniformInt(rng, 0, t), y + UniformInt(rng, 0, t));
        for (int k = 0; k < 4; ++k) {
          const cv::Point q = p + cv::Point(UniformInt(rng, -t / 3, t / 3),
                                            UniformInt(rng, -t / 3, t / 3));
          cv::line(img, p, q, cv::Scalar::all(70), 1, cv::LINE_AA);
          p = q;
        }
      }
      for (int k = UniformInt(rng, 0, 3); k > 0; --k) {  // Litter, leaves.
        const cv::Point c(x + UniformInt(rng, 0, t), y + UniformInt(rng, 0, t));
        const int r = std::max(2, Px(Uniform(rng, 0.01, 0.04), tpm));
        cv::ellipse(img, c, cv::Size(r, std::max(1, r / 2)),
                    Uniform(rng, 0, 180), 0, 360, RandomColor(rng, 20, 200),
                    cv::FILLED, cv::LINE_AA);
      }
      if (UniformInt(rng, 0, 3) == 0) {  // Gum or a stain.
        cv::circle(img, {x + UniformInt(rng, 0, t), y + UniformInt(rng, 0, t)},
                   UniformInt(rng, 2, std::max(3, t / 8)),
                   cv::Scalar::all(Uniform(rng, 60, 120)), cv::FILLED,
                   cv::LINE_AA);
      }
    }
  }
  for (int y = 0; y < h; y += t)
    cv::line(img, {0, y}, {w, y}, cv::Scalar::all(90), 2);
  for (int x = 0; x < w; x += t)
    cv::line(img, {x, 0}, {x, h}, cv::Scalar::all(90), 2);
  const int curb = Px(0.25, tpm);
  cv::rectangle(img, cv::Rect(0, curb_at_top ? 0 : h - curb, w, curb),
                cv::Scalar(175, 180, 185), cv::FILLED);
  Weather(img, tpm, 1.2, rng);
  return img;
}

cv::Mat Plaster(int w, int h, double tpm, const cv::Scalar& base, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, base);
  Weather(img, tpm, 1.5, rng);
  return img;
}

cv::Mat Metal(int w, int h, double tpm, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, Jitter(cv::Scalar(95, 100, 100), 0.2, rng));
  // Stickers and rust spots.
  for (int i = 0; i < std::max(1, h / Px(0.8, tpm)); ++i) {
    const int sw = std::max(4, w * 3 / 4);
    const int sh = Px(Uniform(rng, 0.05, 0.15), tpm);
    const cv::Rect r(UniformInt(rng, 0, std::max(0, w - sw)),
                     UniformInt(rng, 0, std::max(0, h - sh)), sw, sh);
    cv::rectangle(img, r & cv::Rect(0, 0, w, h), RandomColor(rng), cv::FILLED);
    DrawText(img, RandomText(rng, 3), {r.x, r.y + r.height - 1}, r.height * 0.6,
             RandomColor(rng), rng);
  }
  Weather(img, tpm, 1.5, rng);
  return img;
}

cv::Mat WoodPlanks(int w, int h, double tpm, double plank_m, bool along_x,
                   Rng& rng) {
  cv::Mat img(h, w, CV_8UC3);
  const cv::Scalar base = Jitter(cv::Scalar(60, 100, 150), 0.15, rng);
  const int p = std::max(3, Px(plank_m, tpm));
  const int across = along_x ? h : w;
  const int along = along_x ? w : h;
  for (int a = 0; a < across; a += p) {
    int b = -UniformInt(rng, 0, Px(2.0, tpm));
    while (b < along) {
      const int len = Px(Uniform(rng, 0.8, 2.4), tpm);
      const cv::Rect r =
          along_x ? cv::Rect(b, a, len, p) : cv::Rect(a, b, p, len);
      cv::rectangle(img, r, Jitter(base, 0.2, rng), cv::FILLED);
      cv::rectangle(img, r, base * 0.45, 1);
      b += len;
    }
  }
  // Streaky grain along the planks.
  cv::Mat n =
      FractalNoise(along_x ? cv::Size(w / 8 + 1, h) : cv::Size(w, h / 8 + 1),
                   0.05 * tpm, 4, 0.6, rng);
  cv::resize(n, n, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
  Modulate(img, n, 0.25);
  // Knots.
  for (int i = 0; i < w * h / std::max(1.0, tpm * tpm * 0.4); ++i) {
    cv::ellipse(img, {UniformInt(rng, 0, w - 1), UniformInt(rng, 0, h - 1)},
                cv::Size(Px(0.02, tpm) + 1, Px(0.012, tpm) + 1),
                along_x ? 0 : 90, 0, 360, base * 0.5, cv::FILLED, cv::LINE_AA);
  }
  Weather(img, tpm, 0.6, rng);
  return img;
}

cv::Mat Books(int w, int h, double tpm, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(40, 70, 100));
  const int shelf = Px(0.4, tpm);
  for (int y = 0; y + shelf <= h; y += shelf) {
    cv::rectangle(img, cv::Rect(0, y + shelf - Px(0.03, tpm), w, Px(0.03, tpm)),
                  cv::Scalar(50, 90, 130), cv::FILLED);
    int x = UniformInt(rng, 0, Px(0.1, tpm));
    while (x < w) {
      const int bw = Px(Uniform(rng, 0.02, 0.07), tpm);
      const int bh =
          static_cast<int>((shelf - Px(0.05, tpm)) * Uniform(rng, 0.6, 1.0));
      const int top = y + shelf - Px(0.03, tpm) - bh;
      const cv::Scalar c = RandomColor(rng, 20, 220);
      cv::rectangle(img, cv::Rect(x, top, bw, bh), c, cv::FILLED);
      cv::line(img, {x, top + bh / 5}, {x + bw, top + bh / 5}, c * 1.4, 1);
      cv::line(img, {x, top + bh * 4 / 5}, {x + bw, top + bh * 4 / 5}, c * 0.6,
               1);
      x += bw + (UniformInt(rng, 0, 12) == 0 ? Px(0.1, tpm) : 0);
    }
  }
  Weather(img, tpm, 0.5, rng);
  return img;
}

cv::Mat CeilingTiles(int w, int h, double tpm, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(200, 205, 205));
  const int t = Px(0.6, tpm);
  cv::Mat n = FractalNoise(img.size(), 0.02 * tpm, 3, 0.6, rng);
  Modulate(img, n, 0.12);
  for (int y = 0; y < h; y += t)
    cv::line(img, {0, y}, {w, y}, cv::Scalar::all(120), 2);
  for (int x = 0; x < w; x += t)
    cv::line(img, {x, 0}, {x, h}, cv::Scalar::all(120), 2);
  for (int i = 0; i < w * h / (t * t * 6) + 1; ++i) {  // Vents and stains.
    const cv::Rect r(UniformInt(rng, 0, w / t) * t + t / 4,
                     UniformInt(rng, 0, h / t) * t + t / 4, t / 2, t / 2);
    cv::rectangle(img, r, cv::Scalar::all(150), cv::FILLED);
    for (int k = r.y; k < r.y + r.height; k += 4) {
      cv::line(img, {r.x, k}, {r.x + r.width, k}, cv::Scalar::all(90), 1);
    }
  }
  Weather(img, tpm, 0.8, rng);
  return img;
}

cv::Mat Chalkboard(int w, int h, double tpm, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(40, 50, 35));
  const int lines = std::max(3, h / Px(0.09, tpm));
  for (int i = 1; i < lines; ++i) {
    DrawText(img, RandomText(rng, UniformInt(rng, 6, 16)),
             {Px(0.05, tpm), i * h / lines}, Px(0.045, tpm),
             cv::Scalar(225, 230, 230), rng);
    DrawText(img,
             std::to_string(UniformInt(rng, 1, 19)) + "." +
                 std::to_string(UniformInt(rng, 10, 99)),
             {w - Px(0.25, tpm), i * h / lines}, Px(0.045, tpm),
             cv::Scalar(150, 230, 240), rng);
  }
  DrawShapes(img, cv::Rect(0, 0, w, h), 3, rng);
  cv::rectangle(img, cv::Rect(0, 0, w, h), cv::Scalar(40, 80, 120),
                Px(0.04, tpm));
  Weather(img, tpm, 0.6, rng);
  return img;
}

cv::Mat VanSide(int w, int h, double tpm, Rng& rng) {
  cv::Mat img(h, w, CV_8UC3, Jitter(cv::Scalar(235, 235, 235), 0.05, rng));
  cv::rectangle(img, cv::Rect(0, h * 2 / 3, w, h / 3), RandomColor(rng),
                cv::FILLED);
  DrawText(img, RandomText(rng, 8), {w / 10, h / 2}, h * 0.15,
           RandomColor(rng, 0, 120), rng);
  DrawText(img, RandomText(rng, 14), {w / 10, h * 3 / 5}, h * 0.05,
           cv::Scalar::all(40), rng);
  DrawShapes(img, cv::Rect(w * 2 / 3, h / 8, w / 4, h / 3), 6, rng);
  for (int i = 0; i < 2; ++i) {  // Wheels.
    cv::circle(img, {w * (1 + 3 * i) / 5, h}, Px(0.35, tpm),
               cv::Scalar::all(25), cv::FILLED, cv::LINE_AA);
    cv::circle(img, {w * (1 + 3 * i) / 5, h}, Px(0.18, tpm),
               cv::Scalar::all(150), cv::FILLED, cv::LINE_AA);
  }
  Weather(img, tpm, 0.7, rng);
  return img;
}

cv::Mat Marker(int size) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar::all(0));
  const double c = (size - 1) / 2.0;
  const double r = size / 6.0;
  // Exact area-coverage disc, so the rendered centroid is unbiased.
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      int inside = 0;
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          const double dx = x - c + (sx + 0.5) / 4 - 0.5;
          const double dy = y - c + (sy + 0.5) / 4 - 0.5;
          inside += dx * dx + dy * dy <= r * r;
        }
      }
      img.at<cv::Vec3b>(y, x) =
          cv::Vec3b::all(static_cast<uint8_t>(inside * 255 / 16));
    }
  }
  return img;
}

namespace {

// A facade's wall colour, and its brickwork when `brick`.
cv::Mat FacadeWall(int w, int h, double tpm, bool brick, Rng& rng,
                   cv::Scalar* base_out) {
  const cv::Scalar base =
      brick
          ? cv::Scalar(60, 75, 150)
          : Jitter(
                std::vector<cv::Scalar>{{170, 200, 220},
                                        {200, 200, 195},
                                        {120, 160, 200},
                                        {180, 170, 150},
                                        {150, 190, 170}}[UniformInt(rng, 0, 4)],
                0.1, rng);
  cv::Mat img(h, w, CV_8UC3, base);
  if (brick) {
    // Regular running bond with small per-brick variation: repetitive on
    // purpose.
    const int bw = Px(0.215, tpm), bh = Px(0.065, tpm),
              mortar = std::max(1, Px(0.01, tpm));
    img.setTo(cv::Scalar(170, 175, 180));
    for (int row = 0, y = 0; y < h; ++row, y += bh + mortar) {
      for (int x = (row % 2) ? -(bw + mortar) / 2 : 0; x < w;
           x += bw + mortar) {
        cv::rectangle(img, cv::Rect(x, y, bw, bh), Jitter(base, 0.06, rng),
                      cv::FILLED);
      }
    }
  }
  *base_out = base;
  return img;
}

// Where a facade's floors and window bays are, metres.
struct FacadeLayout {
  double floor_m = 0.0;   // Floor height.
  double ground_m = 0.0;  // Ground floor height.
  double win_w = 0.0, win_h = 0.0;
  double bay = 0.0;  // Window bay width.
  int bays = 1;
  double margin = 0.0;  // Either side of the bays.
};

FacadeLayout RandomFacadeLayout(int w, double tpm, Rng& rng) {
  FacadeLayout l;
  l.floor_m = Uniform(rng, 3.0, 3.6);
  l.ground_m = Uniform(rng, 3.8, 4.5);
  l.win_w = Uniform(rng, 1.0, 1.6);
  l.win_h = Uniform(rng, 1.4, 1.9);
  l.bay = Uniform(rng, 2.4, 3.4);
  l.bays = std::max(1, static_cast<int>((w / tpm - 0.8) / l.bay));
  l.margin = (w / tpm - l.bays * l.bay) / 2.0;
  return l;
}

// Cornices between floors and at the top, and the upper-floor windows.
void DrawUpperFloors(cv::Mat& img, const FacadeLayout& l,
                     const cv::Scalar& base, double tpm, bool brick, Rng& rng) {
  const int w = img.cols, h = img.rows;
  const double floor_m = l.floor_m, ground_m = l.ground_m, win_w = l.win_w,
               win_h = l.win_h, bay = l.bay, margin = l.margin;
  const int bays = l.bays;
  // Cornices between floors and at the top.
  const cv::Scalar trim = brick ? cv::Scalar(190, 195, 200) : base * 1.15;
  for (double z = ground_m; z < h / tpm - 1.0; z += floor_m) {
    const int y = h - Px(z, tpm);
    cv::rectangle(img, cv::Rect(0, y - Px(0.15, tpm), w, Px(0.15, tpm)), trim,
                  cv::FILLED);
    cv::line(img, {0, y}, {w, y}, trim * 0.6, std::max(1, Px(0.02, tpm)));
  }
  cv::rectangle(img, cv::Rect(0, 0, w, Px(0.4, tpm)), trim * 0.9, cv::FILLED);
  // Upper-floor windows.
  for (double z = ground_m + 0.9; z + win_h < h / tpm - 0.5; z += floor_m) {
    for (int b = 0; b < bays; ++b) {
      const double x = margin + b * bay + (bay - win_w) / 2;
      const cv::Rect r(Px(x, tpm), h - Px(z + win_h, tpm), Px(win_w, tpm),
                       Px(win_h, tpm));
      DrawWindow(img, r, tpm, rng);
      if (!brick &&
          UniformInt(rng, 0, 5) == 0) {  // A balcony rail or flower box.
        cv::rectangle(
            img, cv::Rect(r.x - 4, r.y + r.height, r.width + 8, Px(0.25, tpm)),
            RandomColor(rng, 20, 120), cv::FILLED);
        DrawShapes(
            img,
            cv::Rect(r.x, r.y + r.height - Px(0.2, tpm), r.width, Px(0.2, tpm)),
            5, rng);
      }
    }
  }
}

// A shop's ground floor: a sign with text and display windows beside the
// door.
void DrawShopfront(cv::Mat& img, const FacadeLayout& l, const cv::Rect* door,
                   double tpm, Rng& rng) {
  const int w = img.cols, h = img.rows;
  const double ground_m = l.ground_m;
  const cv::Rect sign(Px(0.3, tpm), h - Px(ground_m - 0.2, tpm),
                      w - Px(0.6, tpm), Px(Uniform(rng, 0.6, 0.9), tpm));
  cv::rectangle(img, sign, RandomColor(rng), cv::FILLED);
  cv::rectangle(img, sign, RandomColor(rng), std::max(2, Px(0.04, tpm)));
  const std::string name = RandomText(rng, UniformInt(rng, 5, 12));
  DrawText(
      img, name,
      {sign.x + Px(Uniform(rng, 0.3, 2.0), tpm), sign.y + sign.height * 3 / 4},
      sign.height * 0.55, RandomColor(rng, 0, 255), rng);
  DrawShapes(img,
             cv::Rect(sign.x + sign.width - sign.height * 2, sign.y,
                      sign.height * 2, sign.height),
             4, rng);
  for (double x = 0.4; x + 1.2 < w / tpm - 0.4; x += Uniform(rng, 2.0, 3.5)) {
    const cv::Rect r(Px(x, tpm), h - Px(2.9, tpm),
                     Px(Uniform(rng, 1.2, 2.2), tpm), Px(2.2, tpm));
    if ((r & *door).area() > 0) continue;
    DrawWindow(img, r, tpm, rng);
    DrawShapes(img, cv::Rect(r.x, r.y + r.height / 2, r.width, r.height / 2), 6,
               rng);
    DrawText(img, RandomText(rng, 6), {r.x + r.width / 8, r.y + r.height / 3},
             Px(0.08, tpm), cv::Scalar(240, 240, 240), rng);
  }
}

// Small barred ground-floor windows of the brick block.
void DrawBarredWindows(cv::Mat& img, const FacadeLayout& l,
                       const cv::Rect* door, double tpm, Rng& rng) {
  const int h = img.rows;
  const double win_w = l.win_w, bay = l.bay, margin = l.margin;
  const int bays = l.bays;
  for (int b = 0; b < bays; ++b) {  // Small barred ground-floor windows.
    const double x = margin + b * bay + (bay - win_w) / 2;
    const cv::Rect r(Px(x, tpm), h - Px(2.6, tpm), Px(win_w, tpm),
                     Px(1.2, tpm));
    if ((r & *door).area() > 0) continue;
    DrawWindow(img, r, tpm, rng);
  }
}

// Near the ground: a darker plinth with graffiti tags, clutter and a drain
// pipe.
void DrawStreetLevel(cv::Mat& img, double tpm, bool brick, Rng& rng) {
  const int w = img.cols, h = img.rows;
  // A darker plinth with dirt and graffiti tags near the ground.
  cv::Mat plinth = img(cv::Rect(0, h - Px(0.5, tpm), w, Px(0.5, tpm)));
  plinth *= 0.75;
  if (!brick) {
    for (int i = 0; i < UniformInt(rng, 0, 3); ++i) {
      DrawText(img, RandomText(rng, UniformInt(rng, 3, 6)),
               {UniformInt(rng, 0, std::max(1, w - Px(1.0, tpm))),
                h - Px(Uniform(rng, 0.6, 1.4), tpm)},
               Px(Uniform(rng, 0.15, 0.3), tpm), RandomColor(rng, 0, 255), rng);
    }
  }
  DrawClutter(img, tpm, brick ? 0.05 : 0.6, rng);
  if (!brick) {  // A drain pipe at one end.
    const int x = UniformInt(rng, 0, 1) ? Px(0.15, tpm) : w - Px(0.15, tpm);
    cv::line(img, {x, 0}, {x, h}, cv::Scalar::all(Uniform(rng, 60, 140)),
             Px(0.08, tpm));
    for (int y = Px(0.5, tpm); y < h; y += Px(1.5, tpm)) {
      cv::rectangle(
          img, cv::Rect(x - Px(0.06, tpm), y, Px(0.12, tpm), Px(0.03, tpm)),
          cv::Scalar::all(40), cv::FILLED);
    }
  }
}

}  // namespace

cv::Mat Facade(int w, int h, double tpm, bool brick, const cv::Rect& door_rect,
               Rng& rng) {
  const cv::Rect* door = &door_rect;
  cv::Scalar base;
  cv::Mat img = FacadeWall(w, h, tpm, brick, rng, &base);
  const FacadeLayout layout = RandomFacadeLayout(w, tpm, rng);
  DrawUpperFloors(img, layout, base, tpm, brick, rng);
  if (!brick) {
    DrawShopfront(img, layout, door, tpm, rng);
  } else {
    DrawBarredWindows(img, layout, door, tpm, rng);
  }
  DrawDoor(img, *door, tpm, rng);
  DrawStreetLevel(img, tpm, brick, rng);
  Weather(img, tpm, brick ? 0.6 : 1.3, rng);
  return img;
}

cv::Mat CafeWall(int w, int h, double tpm, const cv::Rect* door, Rng& rng) {
  const cv::Scalar paint =
      Jitter(std::vector<cv::Scalar>{{150, 190, 215},
                                     {120, 150, 110},
                                     {90, 110, 160},
                                     {200, 205, 205}}[UniformInt(rng, 0, 3)],
             0.1, rng);
  cv::Mat img(h, w, CV_8UC3, paint);
  // Faint wallpaper pattern.
  const int step = Px(Uniform(rng, 0.15, 0.3), tpm);
  for (int y = step / 2; y < h; y += step) {
    for (int x = (y / step % 2) * step / 2; x < w; x += step) {
      cv::circle(img, {x, y}, std::max(1, step / 8), paint * 0.9, cv::FILLED,
                 cv::LINE_AA);
    }
  }
  const int wainscot = Px(1.0, tpm);
  cv::Mat wood = WoodPlanks(w, wainscot, tpm, 0.12, false, rng);
  wood.copyTo(img(cv::Rect(0, h - wainscot, w, wainscot)));
  cv::rectangle(img,
                cv::Rect(0, h - wainscot - Px(0.05, tpm), w, Px(0.05, tpm)),
                cv::Scalar(40, 70, 100), cv::FILLED);
  cv::rectangle(img, cv::Rect(0, Px(0.3, tpm), w, Px(0.03, tpm)), paint * 0.7,
                cv::FILLED);
  if (door != nullptr) DrawDoor(img, *door, tpm, rng);
  // Electrical outlets and switches.
  for (int x = Px(Uniform(rng, 0.5, 2.0), tpm); x < w;
       x += Px(Uniform(rng, 1.5, 3.5), tpm)) {
    const cv::Rect r(x, h - Px(Uniform(rng, 0.3, 1.3), tpm), Px(0.08, tpm),
                     Px(0.12, tpm));
    if (door != nullptr && (r & *door).area() > 0) continue;
    cv::rectangle(img, r & cv::Rect(0, 0, w, h), cv::Scalar(235, 235, 235),
                  cv::FILLED);
  }
  DrawClutter(img, tpm, 0.3, rng);
  Weather(img, tpm, 0.8, rng);
  return img;
}

Texture MakeTexture(const cv::Mat& bgr) {
  Texture t;
  cv::Mat level = bgr;
  while (true) {
    Texture::Level l;
    l.width = level.cols;
    l.height = level.rows;
    l.bgr.resize(level.total() * 3);
    cv::Mat view(level.rows, level.cols, CV_8UC3, l.bgr.data());
    level.copyTo(view);
    t.levels.push_back(std::move(l));
    if (level.cols <= 1 && level.rows <= 1) break;
    cv::Mat next;
    cv::resize(
        level, next,
        cv::Size(std::max(1, level.cols / 2), std::max(1, level.rows / 2)), 0,
        0, cv::INTER_AREA);
    level = next;
  }
  return t;
}

}  // namespace vl::synth::tex
