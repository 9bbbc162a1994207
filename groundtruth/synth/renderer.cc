#include "groundtruth/synth/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "groundtruth/synth/scene.h"
#include "localizer/base/error.h"

namespace vl::synth {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr float kNear = 0.05f;  // Near clipping distance, metres.
constexpr int kBandRows = 8;    // Rows per parallel task.
constexpr int kMaxAniso = 8;    // Most footprint samples per pixel.

// Internal (supersampled) intrinsics and the undistorted ray of every pixel.
struct Rays {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool separable = true;      // Pinhole: x depends on the column only.
  std::vector<float> xs, ys;  // Separable normalised coordinates.
  std::vector<float> xy;      // Per pixel (x, y) when distorted.
  const Camera* camera = nullptr;
  double max_r2 = 0;  // Largest squared normalised radius inside the image.
  // Distorted: the box of the undistorted rays of the image's pixels.
  Eigen::Vector2d undistorted_lo{0, 0}, undistorted_hi{0, 0};

  void At(int x, int y, float* xn, float* yn) const {
    if (separable) {
      *xn = xs[x];
      *yn = ys[y];
    } else {
      const std::size_t i = 2 * (static_cast<std::size_t>(y) * width + x);
      *xn = xy[i];
      *yn = xy[i + 1];
    }
  }
};

Eigen::Vector2d Distort(const Camera& c, double x, double y) {
  Eigen::Vector2d d;
  DistortNormalized(c, x, y, &d.x(), &d.y());
  return d;
}

void ForRange(ThreadPool* pool, int n,
              const std::function<void(std::size_t)>& body) {
  if (pool != nullptr) {
    pool->ParallelFor(0, n, body);
  } else {
    for (int i = 0; i < n; ++i) body(i);
  }
}

Rays MakeRays(const Camera& camera, int s, ThreadPool* pool) {
  Rays r;
  r.camera = &camera;
  r.width = camera.width * s;
  r.height = camera.height * s;
  r.fx = camera.fx * s;
  r.fy = camera.fy * s;
  r.cx = (camera.cx + 0.5) * s - 0.5;
  r.cy = (camera.cy + 0.5) * s - 0.5;
  r.separable = !camera.HasDistortion();
  if (r.separable) {
    r.xs.resize(r.width);
    r.ys.resize(r.height);
    for (int x = 0; x < r.width; ++x)
      r.xs[x] = static_cast<float>((x - r.cx) / r.fx);
    for (int y = 0; y < r.height; ++y)
      r.ys[y] = static_cast<float>((y - r.cy) / r.fy);
    const double ax = std::max(r.cx, r.width - 1 - r.cx) / r.fx;
    const double ay = std::max(r.cy, r.height - 1 - r.cy) / r.fy;
    r.max_r2 = ax * ax + ay * ay;
    return r;
  }
  r.xy.resize(2 * static_cast<std::size_t>(r.width) * r.height);
  std::vector<double> row_r2(r.height, 0.0);
  ForRange(pool, r.height, [&](std::size_t y) {
    for (int x = 0; x < r.width; ++x) {
      // Distorted normalised target; Newton-free fixed point as OpenCV does.
      const double xd = (x - r.cx) / r.fx,
                   yd = (static_cast<int>(y) - r.cy) / r.fy;
      double xu = xd, yu = yd;
      for (int it = 0; it < 20; ++it) {
        const Eigen::Vector2d d = Distort(camera, xu, yu);
        xu -= d.x() - xd;
        yu -= d.y() - yd;
      }
      const std::size_t i = 2 * (y * r.width + x);
      r.xy[i] = static_cast<float>(xu);
      r.xy[i + 1] = static_cast<float>(yu);
      row_r2[y] = std::max(row_r2[y], xu * xu + yu * yu);
    }
  });
  r.max_r2 = *std::max_element(row_r2.begin(), row_r2.end());
  r.undistorted_lo = {1e30, 1e30};
  r.undistorted_hi = {-1e30, -1e30};
  for (std::size_t i = 0; i < r.xy.size(); i += 2) {
    for (int a = 0; a < 2; ++a) {
      r.undistorted_lo[a] = std::min<double>(r.undistorted_lo[a], r.xy[i + a]);
      r.undistorted_hi[a] = std::max<double>(r.undistorted_hi[a], r.xy[i + a]);
    }
  }
  // Half a pixel beyond the pixel centres' rays, and float rounding.
  for (int a = 0; a < 2; ++a) {
    const double margin = 1.0 / (a == 0 ? r.fx : r.fy);
    r.undistorted_lo[a] -= margin;
    r.undistorted_hi[a] += margin;
  }
  return r;
}

bool SameIntrinsics(const Camera& a, const Camera& b) {
  return a.model == b.model && a.width == b.width && a.height == b.height &&
         a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
         a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 && a.p2 == b.p2 &&
         a.k3 == b.k3 && a.k4 == b.k4 && a.k5 == b.k5 && a.k6 == b.k6;
}

// MakeRays, kept per calling thread for the last camera: a distorted lens's
// rays (20 fixed-point steps per pixel) cost about what shading a frame
// does, and a video renders one camera throughout.
const Rays& CachedRays(const Camera& camera, int s, ThreadPool* pool) {
  thread_local Camera cached_camera;
  thread_local int cached_s = 0;
  thread_local Rays rays;
  if (cached_s != s || !SameIntrinsics(cached_camera, camera)) {
    cached_camera = camera;
    rays = MakeRays(cached_camera, s, pool);
    cached_s = s;
  }
  rays.camera = &cached_camera;
  return rays;
}

// A surface set up for one frame: plane and axes in camera coordinates, so
// that for the pixel ray d = (xn, yn, 1): depth t = c / (n . d), hit point
// t * d, texture coordinates u = t (U . d) - u0, v = t (V . d) - v0.
struct Prepared {
  int index = 0;
  Vector3f n, U, V;
  float c = 0, u0 = 0, v0 = 0;
  float size_u = 0, size_v = 0;
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;  // Inclusive pixel bounds.
  // The projected outline (pinhole only; empty: use the bounds), for exact
  // row spans.
  std::vector<Eigen::Vector2f> outline;
  float tile_u = 0, tile_v = 0;  // Texture repeat, metres; 0: stretched.
  Vector3d normal_world;         // Unit.

  // Conservative pixel columns [*xa, *xb] of row y.
  void Span(int y, int* xa, int* xb) const {
    *xa = x0;
    *xb = x1;
    if (outline.empty()) return;
    const float lo_y = y - 0.5f, hi_y = y + 0.5f;
    float lo = 1e30f, hi = -1e30f;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Eigen::Vector2f& a = outline[i];
      const Eigen::Vector2f& b = outline[(i + 1) % outline.size()];
      const float ey0 = std::min(a.y(), b.y()), ey1 = std::max(a.y(), b.y());
      if (ey1 < lo_y || ey0 > hi_y) continue;
      if (ey1 - ey0 < 1e-6f) {
        lo = std::min({lo, a.x(), b.x()});
        hi = std::max({hi, a.x(), b.x()});
        continue;
      }
      for (const float yy : {std::max(lo_y, ey0), std::min(hi_y, ey1)}) {
        const float x =
            a.x() + (b.x() - a.x()) * ((yy - a.y()) / (b.y() - a.y()));
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    if (lo > hi) {  // The row misses the outline.
      *xb = *xa - 1;
      return;
    }
    *xa = std::max(x0, static_cast<int>(std::max(std::floor(lo), -1e6f)) - 1);
    *xb = std::min(x1, static_cast<int>(std::min(std::ceil(hi), 1e6f)) + 1);
  }
};

bool Active(Content content, bool alternate) {
  return content == Content::kAlways ||
         (content == Content::kAlternateOnly) == alternate;
}

// The pixel bounds of a distorted lens's view of `poly` (camera
// coordinates, in front of the near plane): its projection clipped to the
// box of the image's undistorted rays, every ray that reaches a pixel being
// in it, then sampled densely along the edges through the distortion.
bool DistortedBounds(const Rays& rays, const std::vector<Vector3d>& poly,
                     Prepared* p) {
  std::vector<Eigen::Vector2d> clipped;
  for (const Vector3d& q : poly)
    clipped.emplace_back(q.x() / q.z(), q.y() / q.z());
  // Sutherland-Hodgman against x >= lo.x, x <= hi.x, y >= lo.y, y <= hi.y.
  for (int side = 0; side < 4 && !clipped.empty(); ++side) {
    const int axis = side / 2;
    const double sign = side % 2 == 0 ? 1.0 : -1.0;
    const double edge =
        side % 2 == 0 ? rays.undistorted_lo[axis] : rays.undistorted_hi[axis];
    const auto inside = [&](const Eigen::Vector2d& v) {
      return sign * (v[axis] - edge) >= 0.0;
    };
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < clipped.size(); ++i) {
      const Eigen::Vector2d& a = clipped[i];
      const Eigen::Vector2d& b = clipped[(i + 1) % clipped.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) {
        out.push_back(a + (b - a) * ((edge - a[axis]) / (b[axis] - a[axis])));
      }
    }
    clipped = std::move(out);
  }
  if (clipped.empty()) return false;
  double minx = 1e30, maxx = -1e30, miny = 1e30, maxy = -1e30;
  constexpr int kSteps = 16;
  for (std::size_t i = 0; i < clipped.size(); ++i) {
    const Eigen::Vector2d& a = clipped[i];
    const Eigen::Vector2d& b = clipped[(i + 1) % clipped.size()];
    for (int k = 0; k < kSteps; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / kSteps);
      const Eigen::Vector2d d = Distort(*rays.camera, q.x(), q.y());
      const double px = rays.fx * d.x() + rays.cx,
                   py = rays.fy * d.y() + rays.cy;
      minx = std::min(minx, px);
      maxx = std::max(maxx, px);
      miny = std::min(miny, py);
      maxy = std::max(maxy, py);
    }
  }
  p->x0 = std::max(0, static_cast<int>(std::floor(minx)) - 1);
  p->y0 = std::max(0, static_cast<int>(std::floor(miny)) - 1);
  p->x1 = std::min(rays.width - 1, static_cast<int>(std::ceil(maxx)) + 1);
  p->y1 = std::min(rays.height - 1, static_cast<int>(std::ceil(maxy)) + 1);
  return p->x0 <= p->x1 && p->y0 <= p->y1;
}

// Pixel bounds of a surface: its outline clipped at the near plane and
// projected (sampled densely along the edges when the lens distorts).
bool Bounds(const Rays& rays, const std::array<Vector3d, 4>& corners_cam,
            Prepared* p) {
  std::vector<Vector3d> poly;
  for (int i = 0; i < 4; ++i) {
    const Vector3d& a = corners_cam[i];
    const Vector3d& b = corners_cam[(i + 1) % 4];
    const bool ain = a.z() >= kNear, bin = b.z() >= kNear;
    if (ain) poly.push_back(a);
    if (ain != bin)
      poly.push_back(a + (b - a) * ((kNear - a.z()) / (b.z() - a.z())));
  }
  if (poly.empty()) return false;
  if (!rays.separable) return DistortedBounds(rays, poly, p);
  double minx = 1e30, maxx = -1e30, miny = 1e30, maxy = -1e30;
  bool full = false;
  const bool distorted = !rays.separable;
  const int steps = distorted ? 16 : 1;
  for (std::size_t i = 0; i < poly.size() && !full; ++i) {
    const Vector3d& a = poly[i];
    const Vector3d& b = poly[(i + 1) % poly.size()];
    for (int k = 0; k < steps; ++k) {
      const Vector3d q = a + (b - a) * (static_cast<double>(k) / steps);
      double x = q.x() / q.z(), y = q.y() / q.z();
      if (distorted) {
        if (x * x + y * y > 1.5 * rays.max_r2) {
          full = true;
          break;
        }
        const Eigen::Vector2d d = Distort(*rays.camera, x, y);
        x = d.x();
        y = d.y();
      }
      const double px = rays.fx * x + rays.cx, py = rays.fy * y + rays.cy;
      if (!distorted) p->outline.emplace_back(px, py);
      minx = std::min(minx, px);
      maxx = std::max(maxx, px);
      miny = std::min(miny, py);
      maxy = std::max(maxy, py);
    }
  }
  if (full) {
    p->x0 = 0;
    p->y0 = 0;
    p->x1 = rays.width - 1;
    p->y1 = rays.height - 1;
    return true;
  }
  // Clamped before the conversion: outlines near the near plane project far
  // outside the image.
  auto lower = [](double v, int limit) {
    return std::max(limit, static_cast<int>(std::max(std::floor(v), -1e6)) - 1);
  };
  auto upper = [](double v, int limit) {
    return std::min(limit, static_cast<int>(std::min(std::ceil(v), 1e6)) + 1);
  };
  p->x0 = lower(minx, 0);
  p->y0 = lower(miny, 0);
  p->x1 = upper(maxx, rays.width - 1);
  p->y1 = upper(maxy, rays.height - 1);
  return p->x0 <= p->x1 && p->y0 <= p->y1;
}

// Largest integer <= x; std::floor is a library call without SSE4.1.
inline int FloorToInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// Bilinear fetch at level texel coordinates (texel centres at i + 0.5).
template <bool kWrap>
inline void Bilinear(const Texture::Level& l, float tu, float tv, float* out) {
  float x = tu - 0.5f, y = tv - 0.5f;
  if (kWrap) {
    // Into [0, size) in floating point: integer modulo costs more than the
    // whole fetch.
    const float w = static_cast<float>(l.width),
                h = static_cast<float>(l.height);
    x -= FloorToInt(x * (1.0f / w)) * w;
    y -= FloorToInt(y * (1.0f / h)) * h;
  }
  const int xi = FloorToInt(x), yi = FloorToInt(y);
  const float ax = x - xi, ay = y - yi;
  int xa, xb, ya, yb;
  if (kWrap) {
    // Rounding can leave x at -0 or size; both wrap onto the grid.
    xa = xi < 0 ? xi + l.width : (xi >= l.width ? xi - l.width : xi);
    xb = xa + 1 == l.width ? 0 : xa + 1;
    ya = yi < 0 ? yi + l.height : (yi >= l.height ? yi - l.height : yi);
    yb = ya + 1 == l.height ? 0 : ya + 1;
  } else {
    xa = std::clamp(xi, 0, l.width - 1);
    xb = std::clamp(xi + 1, 0, l.width - 1);
    ya = std::clamp(yi, 0, l.height - 1);
    yb = std::clamp(yi + 1, 0, l.height - 1);
  }
  const uint8_t* r0 = l.bgr.data() + static_cast<std::size_t>(ya) * l.width * 3;
  const uint8_t* r1 = l.bgr.data() + static_cast<std::size_t>(yb) * l.width * 3;
  const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay),
              w01 = (1 - ax) * ay, w11 = ax * ay;
  for (int c = 0; c < 3; ++c) {
    out[c] += w00 * r0[xa * 3 + c] + w10 * r0[xb * 3 + c] +
              w01 * r1[xa * 3 + c] + w11 * r1[xb * 3 + c];
  }
}

// Anisotropic trilinear filtering over the pixel footprint, given the
// level-0 texel coordinates and their derivatives per pixel. BGR in [0, 255].
template <bool kWrap>
void SampleTexture(const Texture& t, float tu, float tv, float dudx, float dvdx,
                   float dudy, float dvdy, float* out) {
  out[0] = out[1] = out[2] = 0;
  const float lx = std::sqrt(dudx * dudx + dvdx * dvdx);
  const float ly = std::sqrt(dudy * dudy + dvdy * dvdy);
  float major = lx, mu = dudx, mv = dvdx;
  float minor = ly;
  if (ly > lx) {
    major = ly;
    mu = dudy;
    mv = dvdy;
    minor = lx;
  }
  // Footprints near grazing incidence are unbounded; past the coarsest
  // level their size no longer matters.
  constexpr float kMaxFootprint = 1e5f;
  if (major > kMaxFootprint) {
    const float k = kMaxFootprint / major;
    mu *= k;
    mv *= k;
    major = kMaxFootprint;
    minor = std::min(minor, major);
  }
  // Taps along the major axis, each one texel of the chosen level apart at
  // most: a footprint narrower than a texel needs no more taps than its
  // length in texels, since each bilinear tap already spans one.
  int n = 1;
  if (major > 1.0f) {
    n = static_cast<int>(std::min(std::ceil(major / std::max(minor, 1.0f)),
                                  static_cast<float>(kMaxAniso)));
  }
  const float width = std::max(major / n, minor);
  const float lod = width > 1.0f ? std::log2(width) : 0.0f;
  const int last = static_cast<int>(t.levels.size()) - 1;
  int l0 = std::min(static_cast<int>(lod), last);
  // Blend levels only near the middle between them ("brilinear"): most
  // pixels then read one level, with no visible popping.
  float frac = std::clamp((lod - l0 - 0.3f) / 0.4f, 0.0f, 1.0f);
  if (l0 == last) frac = 0;
  if (frac >= 1.0f) {
    ++l0;
    frac = 0;
  }
  const Texture::Level& a = t.levels[l0];
  const float sa_u = static_cast<float>(a.width) / t.levels[0].width;
  const float sa_v = static_cast<float>(a.height) / t.levels[0].height;
  const float wa = (1 - frac) / n;
  float acc_a[3] = {0, 0, 0}, acc_b[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const float s = (i + 0.5f) / n - 0.5f;
    const float u = tu + s * mu, v = tv + s * mv;
    Bilinear<kWrap>(a, u * sa_u, v * sa_v, acc_a);
    if (frac > 0.0f) {
      const Texture::Level& b = t.levels[l0 + 1];
      Bilinear<kWrap>(b, u * b.width / t.levels[0].width,
                      v * b.height / t.levels[0].height, acc_b);
    }
  }
  const float wb = frac / n;
  for (int c = 0; c < 3; ++c) out[c] = acc_a[c] * wa + acc_b[c] * wb;
}

// Light colour of a black body at `kelvin`, relative to 6500 K (BGR gains).
Vector3f WhiteBalance(double kelvin) {
  auto rgb = [](double k) {
    const double t = k / 100.0;
    double r, g, b;
    if (t <= 66) {
      r = 255;
      g = 99.4708025861 * std::log(t) - 161.1195681661;
      b = t <= 19 ? 0 : 138.5177312231 * std::log(t - 10) - 305.0447927307;
    } else {
      r = 329.698727446 * std::pow(t - 60, -0.1332047592);
      g = 288.1221695283 * std::pow(t - 60, -0.0755148492);
      b = 255;
    }
    auto c = [](double v) { return std::clamp(v, 1.0, 255.0) / 255.0; };
    return Vector3d(c(b), c(g), c(r));
  };
  const Vector3d ref = rgb(6500.0), v = rgb(kelvin);
  Vector3d gains = v.cwiseQuotient(ref);
  gains = gains.array().square();  // Gains on linear light.
  return gains.cast<float>();
}

uint64_t Hash(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Standard normal numbers, tabulated once: per-pixel Box-Muller would cost
// as much as the shading.
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(1 << 16);
    for (std::size_t i = 0; i < t.size(); i += 2) {
      const uint64_t h = Hash(i);
      const double u1 = (static_cast<double>(h >> 40) + 0.5) / 16777216.0;
      const double u2 = (static_cast<double>(h & 0xffffff) + 0.5) / 16777216.0;
      const double r = std::sqrt(-2.0 * std::log(u1));
      t[i] = static_cast<float>(r * std::cos(2 * M_PI * u2));
      t[i + 1] = static_cast<float>(r * std::sin(2 * M_PI * u2));
    }
    return t;
  }();
  return table;
}

struct FrameContext {
  const Scene* scene = nullptr;
  const Rays* rays = nullptr;
  Matrix3d world_from_cam_r;
  Vector3d center;
  Vector3d sun;
  bool alternate = false;
  std::vector<const ShadowBox*> boxes;
  // The point lights as float arrays: the per-pixel loop over them then
  // vectorises.
  std::vector<float> light_x, light_y, light_z, light_power;
};

bool InSunShadow(const FrameContext& f, const Vector3d& p, const Vector3d& n) {
  const Vector3d& s = f.sun;
  if (s.z() <= 0) return true;
  for (const CanyonSide& side : f.scene->canyon) {
    const double sy = s.y() * side.outward;
    const double gap =
        (side.y - p.y()) * side.outward;  // > 0: in front of the facade.
    if (sy <= 1e-9 || gap <= 1e-3) continue;
    const double lambda = gap / sy;
    const Vector3d q = p + lambda * s;
    for (const Vector3d& span : side.spans) {
      if (q.x() >= span.x() && q.x() < span.y()) {
        if (q.z() < span.z()) return true;
        break;
      }
    }
  }
  const Vector3d o = p + 1e-3 * n;
  for (const ShadowBox* b : f.boxes) {
    // Cheap rejection: the ray's horizontal extent up to the box top.
    const double reach = (b->max.z() - o.z()) / s.z();
    if (reach <= 0) continue;
    const double ex = o.x() + reach * s.x(), ey = o.y() + reach * s.y();
    if (std::max(o.x(), ex) < b->min.x() || std::min(o.x(), ex) > b->max.x() ||
        std::max(o.y(), ey) < b->min.y() || std::min(o.y(), ey) > b->max.y()) {
      continue;
    }
    double t0 = 1e-4, t1 = 1e30;
    bool hit = true;
    for (int k = 0; k < 3 && hit; ++k) {
      if (std::abs(s[k]) < 1e-12) {
        hit = o[k] >= b->min[k] && o[k] <= b->max[k];
      } else {
        double ta = (b->min[k] - o[k]) / s[k], tb = (b->max[k] - o[k]) / s[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
    }
    if (hit) return true;
  }
  return false;
}

// Rasterises rows [y0, y1): the nearest surface of each pixel (ids, -1 for
// none) and its depth.
void RasterizeBand(const FrameContext& f, const std::vector<Prepared>& prepared,
                   int y0, int y1, float* depth, int* ids) {
  const Rays& r = *f.rays;
  const int w = r.width;
  for (const Prepared& p : prepared) {
    const int ya = std::max(y0, p.y0), yb = std::min(y1 - 1, p.y1);
    for (int y = ya; y <= yb; ++y) {
      int xa, xb;
      p.Span(y, &xa, &xb);
      for (int x = xa; x <= xb; ++x) {
        float xn, yn;
        r.At(x, y, &xn, &yn);
        const float den = p.n.x() * xn + p.n.y() * yn + p.n.z();
        if (std::abs(den) < 1e-9f) continue;
        const float t = p.c / den;
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (t < kNear || t >= depth[i]) continue;
        const float u = t * (p.U.x() * xn + p.U.y() * yn + p.U.z()) - p.u0;
        const float tol = 2e-4f * t;
        if (u < -tol || u > p.size_u + tol) continue;
        const float v = t * (p.V.x() * xn + p.V.y() * yn + p.V.z()) - p.v0;
        if (v < -tol || v > p.size_v + tol) continue;
        depth[i] = t;
        ids[i] = static_cast<int>(&p - prepared.data());
      }
    }
  }
}

// The sky (outdoors) or the dark beyond the room, along a pixel's ray.
void SkyColour(const FrameContext& f, float xn, float yn, float* out) {
  const Scene& scene = *f.scene;
  const Vector3d dir = f.world_from_cam_r * Vector3d(xn, yn, 1.0);
  const float e =
      static_cast<float>(std::clamp(dir.z() / dir.norm() * 2.5, 0.0, 1.0));
  const Vector3f sky =
      scene.outdoor ? Vector3f(scene.sky_horizon * (1 - e) + scene.sky_top * e)
                    : Vector3f(0.02f, 0.02f, 0.02f);
  out[0] = sky.x();
  out[1] = sky.y();
  out[2] = sky.z();
}

// Light arriving at world point `pw` with normal `n` (facing the camera):
// emission, ambient, and the sun (outdoors, unless shadowed) or the point
// lights (indoors).
double Irradiance(const FrameContext& f, const Surface& s, const Vector3d& pw,
                  const Vector3d& n) {
  const Scene& scene = *f.scene;
  double irradiance = s.emission;
  if (scene.outdoor) {
    irradiance += scene.ambient * (0.75 + 0.25 * n.z());
    const double cos_sun = n.dot(f.sun);
    if (cos_sun > 0 && !InSunShadow(f, pw, n))
      irradiance += scene.sun * cos_sun;
    return irradiance;
  }
  irradiance += scene.ambient;
  const float px = static_cast<float>(pw.x()), py = static_cast<float>(pw.y()),
              pz = static_cast<float>(pw.z());
  const float nx = static_cast<float>(n.x()), ny = static_cast<float>(n.y()),
              nz = static_cast<float>(n.z());
  float lit = 0;
  const std::size_t n_lights = f.light_x.size();
  for (std::size_t k = 0; k < n_lights; ++k) {
    const float tx = f.light_x[k] - px, ty = f.light_y[k] - py,
                tz = f.light_z[k] - pz;
    const float d2 = tx * tx + ty * ty + tz * tz + 0.3f;
    const float c = std::max(0.0f, nx * tx + ny * ty + nz * tz);
    lit += f.light_power[k] * c / (d2 * std::sqrt(d2));
  }
  return irradiance + lit;
}

// Shades one pixel's surface hit at depth t: texture filtered over the
// pixel's footprint, times the light arriving there.
void ShadeHit(const FrameContext& f, const Prepared& p, float xn, float yn,
              float t, float* out) {
  const Rays& r = *f.rays;
  const Scene& scene = *f.scene;
  const Surface& s = scene.surfaces[p.index];
  const Texture& tex = *scene.textures[s.texture];
  const float den = p.n.x() * xn + p.n.y() * yn + p.n.z();
  // Footprint: derivative of the hit point per pixel step.
  const Vector3f d(xn, yn, 1.0f);
  const Vector3f dpx = (t / static_cast<float>(r.fx)) *
                       (Vector3f::UnitX() - d * (p.n.x() / den));
  const Vector3f dpy = (t / static_cast<float>(r.fy)) *
                       (Vector3f::UnitY() - d * (p.n.y() / den));
  const float u = t * p.U.dot(d) - p.u0, v = t * p.V.dot(d) - p.v0;
  const bool tiled = p.tile_u > 0;
  const float su = tex.levels[0].width / (tiled ? p.tile_u : p.size_u);
  const float sv = tex.levels[0].height / (tiled ? p.tile_v : p.size_v);
  float albedo[3];
  if (tiled) {
    SampleTexture<true>(tex, u * su, v * sv, p.U.dot(dpx) * su,
                        p.V.dot(dpx) * sv, p.U.dot(dpy) * su, p.V.dot(dpy) * sv,
                        albedo);
  } else {
    SampleTexture<false>(tex, u * su, v * sv, p.U.dot(dpx) * su,
                         p.V.dot(dpx) * sv, p.U.dot(dpy) * su,
                         p.V.dot(dpy) * sv, albedo);
  }
  // Normal facing the camera, in the world.
  Vector3d n = p.normal_world;
  if (den > 0) n = -n;
  const Vector3d pw =
      f.center + f.world_from_cam_r * (Vector3d(xn, yn, 1.0) * t);
  const double irradiance = Irradiance(f, s, pw, n);
  const float e = static_cast<float>(irradiance) / (255.0f * 255.0f);
  for (int c = 0; c < 3; ++c) out[c] = albedo[c] * albedo[c] * e;
}

// Rasterises and shades rows [y0, y1) into linear BGR and depth.
void RenderBand(const FrameContext& f, const std::vector<Prepared>& prepared,
                int y0, int y1, float* linear, float* depth, int* ids) {
  RasterizeBand(f, prepared, y0, y1, depth, ids);
  const Rays& r = *f.rays;
  const int w = r.width;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      float xn, yn;
      r.At(x, y, &xn, &yn);
      if (ids[i] < 0) {
        SkyColour(f, xn, yn, linear + 3 * i);
      } else {
        ShadeHit(f, prepared[ids[i]], xn, yn, depth[i], linear + 3 * i);
      }
    }
  }
}

FrameContext MakeFrameContext(const Scene& scene, const Rays& rays,
                              const Rigid3d& world_from_cam,
                              const Appearance& appearance) {
  FrameContext f;
  f.scene = &scene;
  f.rays = &rays;
  f.world_from_cam_r = world_from_cam.RotationMatrix();
  f.center = world_from_cam.translation;
  f.sun = appearance.sun_direction.normalized();
  f.alternate = appearance.alternate_content;
  for (const ShadowBox& b : scene.shadow_boxes) {
    if (Active(b.content, f.alternate)) f.boxes.push_back(&b);
  }
  for (const PointLight& l : scene.lights) {
    f.light_x.push_back(static_cast<float>(l.position.x()));
    f.light_y.push_back(static_cast<float>(l.position.y()));
    f.light_z.push_back(static_cast<float>(l.position.z()));
    f.light_power.push_back(static_cast<float>(l.power));
  }
  return f;
}

// The active surfaces in camera coordinates with their pixel bounds.
std::vector<Prepared> PrepareSurfaces(const FrameContext& f) {
  const Scene& scene = *f.scene;
  const Matrix3d cam_r = f.world_from_cam_r.transpose();
  const Vector3d cam_t = -(cam_r * f.center);
  std::vector<Prepared> prepared;
  prepared.reserve(scene.surfaces.size());
  for (std::size_t k = 0; k < scene.surfaces.size(); ++k) {
    const Surface& s = scene.surfaces[k];
    if (!Active(s.content, f.alternate)) continue;
    const Vector3d o = cam_r * s.origin + cam_t;
    const Vector3d u = cam_r * s.axis_u, v = cam_r * s.axis_v;
    const std::array<Vector3d, 4> corners = {
        o, o + u * s.size_u, o + u * s.size_u + v * s.size_v, o + v * s.size_v};
    Prepared p;
    if (!Bounds(*f.rays, corners, &p)) continue;
    const Vector3d n = u.cross(v);
    p.index = static_cast<int>(k);
    p.n = n.cast<float>();
    p.c = static_cast<float>(n.dot(o));
    p.U = u.cast<float>();
    p.V = v.cast<float>();
    p.u0 = static_cast<float>(u.dot(o));
    p.v0 = static_cast<float>(v.dot(o));
    p.size_u = static_cast<float>(s.size_u);
    p.size_v = static_cast<float>(s.size_v);
    p.normal_world = s.Normal();
    p.tile_u = static_cast<float>(s.tile_u);
    p.tile_v = static_cast<float>(s.tile_v);
    prepared.push_back(std::move(p));
  }
  return prepared;
}

// Motion blur: each pixel averages the linear image along the path its scene
// point travels between the shutter poses (from its depth).
class MotionBlur {
 public:
  MotionBlur(const Rays& rays, const float* linear, const float* depth,
             const Rigid3d& world_from_cam, const Rigid3d& shutter_open,
             const Rigid3d& shutter_close, double blur)
      : rays_(rays), linear_(linear), depth_(depth), blur_(blur) {
    const Rigid3d open_from_mid = shutter_open.Inverse() * world_from_cam;
    const Rigid3d close_from_mid = shutter_close.Inverse() * world_from_cam;
    open_from_mid_r_ = open_from_mid.RotationMatrix().cast<float>();
    close_from_mid_r_ = close_from_mid.RotationMatrix().cast<float>();
    open_from_mid_t_ = open_from_mid.translation.cast<float>();
    close_from_mid_t_ = close_from_mid.translation.cast<float>();
    moving_ =
        blur > 0 &&
        ((shutter_open.translation - shutter_close.translation).norm() > 1e-9 ||
         shutter_open.rotation.angularDistance(shutter_close.rotation) > 1e-9);
  }

  // The blurred linear colour of pixel (x, y) of the supersampled image.
  void Pixel(int x, int y, float* out) const {
    const int w = rays_.width;
    const std::size_t i = static_cast<std::size_t>(y) * w + x;
    if (!moving_) {
      for (int c = 0; c < 3; ++c) out[c] = linear_[3 * i + c];
      return;
    }
    float xn, yn;
    rays_.At(x, y, &xn, &yn);
    const Vector3f d(xn, yn, 1.0f);
    const bool far = !std::isfinite(depth_[i]);
    // The pixel's scene point in the shutter cameras' coordinates.
    const Vector3f qa =
        far ? Vector3f(open_from_mid_r_ * d)
            : Vector3f(open_from_mid_r_ * (d * depth_[i]) + open_from_mid_t_);
    const Vector3f qb =
        far ? Vector3f(close_from_mid_r_ * d)
            : Vector3f(close_from_mid_r_ * (d * depth_[i]) + close_from_mid_t_);
    if (qa.z() < kNear || qb.z() < kNear) {
      for (int c = 0; c < 3; ++c) out[c] = linear_[3 * i + c];
      return;
    }
    const float fx = static_cast<float>(rays_.fx),
                fy = static_cast<float>(rays_.fy);
    const float bf = static_cast<float>(blur_);
    const float ax = (fx * (qa.x() / qa.z() - xn)) * bf,
                ay = (fy * (qa.y() / qa.z() - yn)) * bf;
    const float bx = (fx * (qb.x() / qb.z() - xn)) * bf,
                by = (fy * (qb.y() / qb.z() - yn)) * bf;
    const float len = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    if (len < 0.3f) {
      for (int c = 0; c < 3; ++c) out[c] = linear_[3 * i + c];
      return;
    }
    // One tap per pixel of the streak (ceil), 2 to 16.
    const int n = std::clamp(static_cast<int>(len) + 1, 2, 16);
    out[0] = out[1] = out[2] = 0;
    for (int k = 0; k < n; ++k) {
      const float s = (k + 0.5f) / n;
      SampleLinear(x + ax + (bx - ax) * s, y + ay + (by - ay) * s, out);
    }
    const float inv = 1.0f / n;
    for (int c = 0; c < 3; ++c) out[c] *= inv;
  }

 private:
  // Bilinear in the linear image, added to acc; width and height >= 2
  // (checked by Render), so the 2x2 neighbourhood of a clamped coordinate is
  // always inside.
  void SampleLinear(float x, float y, float* acc) const {
    const int w = rays_.width, h = rays_.height;
    x = std::clamp(x, 0.0f, static_cast<float>(w - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(h - 1));
    const int xi = std::min(static_cast<int>(x), w - 2);
    const int yi = std::min(static_cast<int>(y), h - 2);
    const float ax = x - xi, ay = y - yi;
    const float* p00 = &linear_[3 * (static_cast<std::size_t>(yi) * w + xi)];
    const float* p01 = p00 + 3 * static_cast<std::size_t>(w);
    for (int c = 0; c < 3; ++c) {
      const float top = p00[c] + ax * (p00[c + 3] - p00[c]);
      const float bottom = p01[c] + ax * (p01[c + 3] - p01[c]);
      acc[c] += top + ay * (bottom - top);
    }
  }

  const Rays& rays_;
  const float* linear_;
  const float* depth_;
  double blur_;
  bool moving_ = false;
  Eigen::Matrix3f open_from_mid_r_, close_from_mid_r_;
  Vector3f open_from_mid_t_, close_from_mid_t_;
};

// From linear light to 8-bit display values: white balance and gain, gamma
// 2 (the inverse of the texture decoding) then the appearance's extra gamma,
// and sensor noise (read noise plus shot noise, from a per-pixel hash of the
// frame's noise seed).
struct DisplayEncoding {
  Vector3f wb;
  bool extra_gamma = false;
  float inv_extra_gamma = 1.0f;
  float read2 = 0.0f;  // Read-noise variance, DN^2.
  float shot = 0.0f;   // Shot-noise variance per DN.
  uint64_t noise_seed = 0;
  const std::vector<float>* normal = nullptr;  // NormalTable().
};

// Output rows [y0, y1): each pixel the mean of its ss x ss blurred samples,
// encoded for display.
void EncodeBand(const MotionBlur& blur, const DisplayEncoding& enc, int ss,
                int y0, int y1, Image& image) {
  const int out_w = image.width();
  const float inv_ss2 = 1.0f / (ss * ss);
  const std::vector<float>& normal = *enc.normal;
  for (int y = y0; y < y1; ++y) {
    uint8_t* row = image.row(y);
    for (int x = 0; x < out_w; ++x) {
      float acc[3] = {0, 0, 0};
      for (int sy = 0; sy < ss; ++sy) {
        for (int sx = 0; sx < ss; ++sx) {
          float v[3];
          blur.Pixel(x * ss + sx, y * ss + sy, v);
          for (int c = 0; c < 3; ++c) acc[c] += v[c];
        }
      }
      const uint64_t key =
          Hash(enc.noise_seed) + static_cast<uint64_t>(y) * out_w + x;
      const uint64_t hk = Hash(key);
      const float g[3] = {normal[hk & 0xffff], normal[(hk >> 16) & 0xffff],
                          normal[(hk >> 32) & 0xffff]};
      for (int c = 0; c < 3; ++c) {
        const float lin = std::max(0.0f, acc[c] * inv_ss2 * enc.wb[c]);
        float display = std::sqrt(lin);
        if (enc.extra_gamma) display = std::pow(display, enc.inv_extra_gamma);
        const float dn = 255.0f * std::min(1.0f, display);
        const float sigma = std::sqrt(enc.read2 + enc.shot * dn);
        const float value = dn + sigma * g[c];
        row[3 * x + c] =
            static_cast<uint8_t>(std::clamp(value + 0.5f, 0.0f, 255.0f));
      }
    }
  }
}

}  // namespace

void RenderOptions::Check() const {
  CheckOption(supersample >= 1 && supersample <= 4,
              "render supersample must be in [1, 4]");
  CheckOption(
      std::isfinite(noise_sigma) && noise_sigma >= 0 && noise_sigma < 100,
      "render noise_sigma must be in [0, 100) DN");
  CheckOption(std::isfinite(shot_noise) && shot_noise >= 0 && shot_noise < 10,
              "render shot_noise must be in [0, 10) DN");
  CheckOption(
      std::isfinite(motion_blur) && motion_blur >= 0 && motion_blur <= 1,
      "render motion_blur must be in [0, 1]");
}

Renderer::Renderer(const World& world, const RenderOptions& options)
    : world_(world), options_(options) {
  options_.Check();
  CheckOption(world_.scene != nullptr,
              "renderer needs a world made by MakeWorld");
}

Image Renderer::Render(const Camera& camera, const Rigid3d& world_from_cam,
                       const Rigid3d& world_from_cam_shutter_open,
                       const Rigid3d& world_from_cam_shutter_close,
                       const Appearance& appearance, uint64_t noise_seed,
                       ThreadPool* pool) const {
  return RenderRollingShutter(
      camera,
      {ExposurePose{world_from_cam, world_from_cam_shutter_open,
                    world_from_cam_shutter_close}},
      appearance, noise_seed, pool);
}

Image Renderer::RenderRollingShutter(const Camera& camera,
                                     const std::vector<ExposurePose>& bands,
                                     const Appearance& appearance,
                                     uint64_t noise_seed,
                                     ThreadPool* pool) const {
  CheckOption(
      camera.width > 0 && camera.height > 0 && camera.fx > 0 && camera.fy > 0,
      "renderer needs a camera with positive size and focal lengths");
  CheckOption(appearance.gain > 0 && appearance.gamma > 0 &&
                  appearance.color_temperature_k > 1000,
              "appearance gain and gamma must be positive, colour temperature "
              "> 1000 K");
  CheckOption(camera.width >= 2 && camera.height >= 2,
              "renderer needs an image of at least 2x2 pixels");
  CheckOption(!bands.empty() && static_cast<int>(bands.size()) <= camera.height,
              "renderer needs 1 to image-height exposure bands");
  const Scene& scene = *world_.scene;
  const int ss = options_.supersample;
  const Rays& rays = CachedRays(camera, ss, pool);
  const int w = rays.width, h = rays.height;
  const std::size_t n_px = static_cast<std::size_t>(w) * h;
  // Per calling thread, reused across frames: page faults on fresh buffers
  // cost more than the rendering of a frame's worth of pixels.
  // Lambdas below must see the caller's buffers, not their own thread's:
  // bind references (thread_local variables are never captured).
  thread_local std::vector<float> linear_buffer, depth_buffer;
  thread_local std::vector<int> id_buffer;
  std::vector<float>& linear = linear_buffer;
  std::vector<float>& depth = depth_buffer;
  std::vector<int>& ids = id_buffer;
  linear.resize(3 * n_px);
  depth.assign(n_px, std::numeric_limits<float>::infinity());
  ids.assign(n_px, -1);

  const int out_h = camera.height;
  const int n_bands = static_cast<int>(bands.size());
  // Output rows [first_row(k), first_row(k + 1)) are band k's.
  const auto first_row = [&](int k) {
    return static_cast<int>(static_cast<long>(out_h) * k / n_bands);
  };
  for (int k = 0; k < n_bands; ++k) {
    const FrameContext f =
        MakeFrameContext(scene, rays, bands[k].world_from_cam, appearance);
    const std::vector<Prepared> prepared = PrepareSurfaces(f);
    const int top = first_row(k) * ss, bottom = first_row(k + 1) * ss;
    ForRange(pool, (bottom - top + kBandRows - 1) / kBandRows,
             [&](std::size_t b) {
               const int y0 = top + static_cast<int>(b) * kBandRows;
               RenderBand(f, prepared, y0, std::min(bottom, y0 + kBandRows),
                          linear.data(), depth.data(), ids.data());
             });
  }

  DisplayEncoding enc;
  enc.wb = WhiteBalance(appearance.color_temperature_k) *
           static_cast<float>(appearance.gain);
  enc.extra_gamma = appearance.gamma != 1.0;
  enc.inv_extra_gamma = static_cast<float>(1.0 / appearance.gamma);
  enc.read2 = static_cast<float>(options_.noise_sigma * options_.noise_sigma);
  enc.shot = static_cast<float>(options_.shot_noise);
  enc.noise_seed = noise_seed;
  enc.normal = &NormalTable();
  Image image(camera.width, out_h, 3);
  for (int k = 0; k < n_bands; ++k) {
    const ExposurePose& p = bands[k];
    const MotionBlur blur(rays, linear.data(), depth.data(), p.world_from_cam,
                          p.shutter_open, p.shutter_close,
                          options_.motion_blur);
    const int top = first_row(k), bottom = first_row(k + 1);
    ForRange(pool, (bottom - top + kBandRows - 1) / kBandRows,
             [&](std::size_t band) {
               const int y0 = top + static_cast<int>(band) * kBandRows;
               EncodeBand(blur, enc, ss, y0, std::min(bottom, y0 + kBandRows),
                          image);
             });
  }
  return image;
}

}  // namespace vl::synth
