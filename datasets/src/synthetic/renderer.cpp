// Over 400 lines: the rasteriser and its textures share the face parametrisation.
// Z-buffer rasteriser for synthetic scenes (synthetic/renderer.h).

#include "cairn/datasets/synthetic/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cairn/graph/error.h"

namespace cairn::synthetic {
namespace {

// ------------------------------------------------------------------ procedural textures

inline std::uint32_t Hash3(std::int32_t x, std::int32_t y, std::uint32_t seed) {
  std::uint32_t h = seed ^ 0x9E3779B9u;
  h ^= static_cast<std::uint32_t>(x) * 0x85EBCA6Bu;
  h = (h ^ (h >> 15)) * 0x2C1B3C6Du;
  h ^= static_cast<std::uint32_t>(y) * 0xC2B2AE35u;
  h = (h ^ (h >> 13)) * 0x297A2D39u;
  h ^= h >> 16;
  return h;
}
inline float Unit(std::uint32_t h) { return static_cast<float>(h >> 8) * (1.0f / 16777216.0f); }

// floor(x) as an integer for |x| < 2^62: exactly std::floor, in half the instructions (without
// SSE4.1, std::floor is a libm call or a long inline sequence).
inline std::int64_t FloorToInt(double x) {
  const auto i = static_cast<std::int64_t>(x);  // truncates towards zero
  return i - static_cast<std::int64_t>(x < static_cast<double>(i));
}

// Value noise in [0, 1) at (x, y) in lattice units.
inline float ValueNoise(double x, double y, std::uint32_t seed) {
  const std::int64_t lx = FloorToInt(x), ly = FloorToInt(y);
  const double fx = static_cast<double>(lx), fy = static_cast<double>(ly);
  const auto ix = static_cast<std::int32_t>(lx), iy = static_cast<std::int32_t>(ly);
  float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = Unit(Hash3(ix, iy, seed)), b = Unit(Hash3(ix + 1, iy, seed));
  const float c = Unit(Hash3(ix, iy + 1, seed)), d = Unit(Hash3(ix + 1, iy + 1, seed));
  const float top = a + (b - a) * tx, bottom = c + (d - c) * tx;
  return top + (bottom - top) * ty;
}

enum class TextureKind { kNoise, kChecker, kSpeckle, kPlain };

struct FaceTexture {
  TextureKind kind = TextureKind::kNoise;
  Eigen::Vector3f c0, c1, c2;  // face colour, contrasting colour, speckle colour
  double cell = 0.05;          // metres: noise base cell / checker square / speckle cell
  float grain = 0.22f;         // amplitude of the 3 mm grain
  float modulation = 1.0f;     // checker and speckle brightness modulation (texture contrast)
  std::uint32_t seed = 0;
};

float Luma(const Eigen::Vector3f& c) { return 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z(); }

FaceTexture MakeFaceTexture(const Primitive& p, int face, double contrast) {
  FaceTexture t;
  const std::uint32_t seed = face < static_cast<int>(p.face_texture_seeds.size())
                                 ? p.face_texture_seeds[face]
                                 : Hash3(p.object_id, face, 0xFACEu);
  t.seed = seed;
  const Eigen::Vector3d base = face < static_cast<int>(p.face_colors.size())
                                   ? p.face_colors[face]
                                   : Eigen::Vector3d(0.5, 0.5, 0.5);
  t.c0 = base.cast<float>().cwiseMax(0.0f).cwiseMin(1.0f);
  const float r0 = Unit(Hash3(1, 0, seed)), r1 = Unit(Hash3(2, 0, seed)),
              r2 = Unit(Hash3(3, 0, seed));
  const float r3 = Unit(Hash3(4, 0, seed)), r4 = Unit(Hash3(5, 0, seed));
  t.kind = r0 < 0.45f ? TextureKind::kNoise
                      : (r0 < 0.7f ? TextureKind::kChecker : TextureKind::kSpeckle);
  // The contrasting colour: a dark shade, a light tint or a second hue of very different
  // brightness.
  if (r1 < 0.5f) {
    t.c1 = t.c0 * (0.08f + 0.2f * r2);
  } else if (r1 < 0.75f) {
    t.c1 = t.c0 + (Eigen::Vector3f::Ones() - t.c0) * (0.55f + 0.35f * r2);
  } else {
    const Eigen::Vector3f other(t.c0.y(), t.c0.z(), t.c0.x());  // rotated hue
    t.c1 = Luma(t.c0) > 0.25f ? Eigen::Vector3f(other * 0.15f)
                              : Eigen::Vector3f((other * 0.5f).array() + 0.45f);
  }
  t.c1 = t.c1.cwiseMin(1.0f);
  t.c2 = r3 < 0.5f ? Eigen::Vector3f(0.9f, 0.9f, 0.85f) : Eigen::Vector3f(0.02f, 0.02f, 0.025f);
  if (p.textureless) {
    t.kind = TextureKind::kPlain;
    t.grain = 0.0f;
  }
  // Weaker texture: the contrasting and speckle colours move towards the face colour.
  const float c = static_cast<float>(contrast);
  t.c1 = t.c0 + c * (t.c1 - t.c0);
  t.c2 = t.c0 + c * (t.c2 - t.c0);
  t.grain *= c;
  t.modulation = c;
  switch (t.kind) {
    case TextureKind::kNoise:
      t.cell = 0.015 + 0.03 * r4;
      break;
    case TextureKind::kChecker:
      t.cell = 0.015 + 0.04 * r4;
      break;
    case TextureKind::kSpeckle:
      t.cell = 0.008 + 0.012 * r4;
      break;
    case TextureKind::kPlain:
      break;
  }
  return t;
}

Eigen::Vector3f EvalTexture(const FaceTexture& t, double s, double u) {
  float m = 0.0f;
  Eigen::Vector3f color = t.c0;
  switch (t.kind) {
    case TextureKind::kNoise: {
      float sum = 0.0f, norm = 0.0f, amp = 1.0f;
      double freq = 1.0 / t.cell;
      for (int o = 0; o < 4; ++o) {
        sum += amp * ValueNoise(s * freq, u * freq, t.seed + 101u * static_cast<std::uint32_t>(o));
        norm += amp;
        amp *= 0.7f;
        freq *= 2.1;
      }
      m = std::clamp((sum / norm - 0.5f) * 3.2f + 0.5f, 0.0f, 1.0f);
      color = t.c1 + (t.c0 - t.c1) * m;
      break;
    }
    case TextureKind::kChecker: {
      const std::int64_t ix = FloorToInt(s / t.cell);
      const std::int64_t iy = FloorToInt(u / t.cell);
      const bool odd = ((ix + iy) & 1) != 0;
      // Some squares get a third shade so that the pattern is not self-similar everywhere.
      const float r = Unit(
          Hash3(static_cast<std::int32_t>(ix), static_cast<std::int32_t>(iy), t.seed ^ 0xC4EC4u));
      color = odd ? t.c1 : t.c0;
      if (r < 0.15f) color = 0.5f * (t.c0 + t.c2);
      const float n = ValueNoise(s / (0.5 * t.cell), u / (0.5 * t.cell), t.seed + 7u);
      color *= 1.0f + t.modulation * (0.4f * n - 0.2f);
      break;
    }
    case TextureKind::kSpeckle: {
      const float coarse = ValueNoise(s / (6.0 * t.cell), u / (6.0 * t.cell), t.seed + 3u);
      color = t.c1 + (t.c0 - t.c1) * std::clamp(0.35f + coarse, 0.0f, 1.0f);
      const double gx = s / t.cell, gy = u / t.cell;
      const double fx = std::floor(gx), fy = std::floor(gy);
      const auto ix = static_cast<std::int32_t>(fx), iy = static_cast<std::int32_t>(fy);
      const std::uint32_t h = Hash3(ix, iy, t.seed ^ 0x5BECu);
      if ((h & 3u) != 0u) {  // 3 cells in 4 hold a dot
        const double cxp = 0.2 + 0.6 * Unit(Hash3(ix, iy, t.seed + 11u));
        const double cyp = 0.2 + 0.6 * Unit(Hash3(ix, iy, t.seed + 13u));
        const double rad = 0.18 + 0.22 * Unit(h);
        const double dx = gx - fx - cxp, dy = gy - fy - cyp;
        if (dx * dx + dy * dy < rad * rad)
          color = ((h >> 2) & 1u) ? t.c2 : Eigen::Vector3f(t.c1 * (1.0f - 0.6f * t.modulation));
      }
      break;
    }
    case TextureKind::kPlain:
      return color;  // the face colour alone, no grain
  }
  // Fine grain everywhere (3 mm cells): the high-frequency detail keypoint detectors need.
  const float g = ValueNoise(s * 333.0, u * 333.0, t.seed ^ 0x6A41u);
  color *= 1.0f + t.grain * (2.0f * g - 1.0f);
  return color.cwiseMax(0.0f).cwiseMin(1.0f);
}

// ------------------------------------------------------------------ tessellation

struct LocalTriangle {
  Eigen::Vector3d v[3];  // unit primitive (box: [-0.5, 0.5]^3, cylinder: diameter 1, height 1)
  int face;
};

std::vector<LocalTriangle> UnitBox() {
  std::vector<LocalTriangle> tris;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  const std::array<std::array<Eigen::Vector3d, 3>, 6> axes{
      {{X, Y, Z}, {-X, Z, Y}, {Y, Z, X}, {-Y, X, Z}, {Z, X, Y}, {-Z, Y, X}}};
  for (int f = 0; f < 6; ++f) {
    const auto& [n, u, v] = axes[f];
    const Eigen::Vector3d c0 = 0.5 * (n - u - v), c1 = 0.5 * (n + u - v), c2 = 0.5 * (n + u + v),
                          c3 = 0.5 * (n - u + v);
    tris.push_back({{c0, c1, c2}, f});
    tris.push_back({{c0, c2, c3}, f});
  }
  return tris;
}

std::vector<LocalTriangle> UnitCylinder(int segments) {
  std::vector<LocalTriangle> tris;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * M_PI * i / segments, a1 = 2 * M_PI * (i + 1) / segments;
    const Eigen::Vector3d b0(0.5 * std::cos(a0), 0.5 * std::sin(a0), -0.5),
        b1(0.5 * std::cos(a1), 0.5 * std::sin(a1), -0.5);
    const Eigen::Vector3d t0(b0.x(), b0.y(), 0.5), t1(b1.x(), b1.y(), 0.5);
    tris.push_back({{b0, b1, t1}, 0});
    tris.push_back({{b0, t1, t0}, 0});
    tris.push_back({{Eigen::Vector3d(0, 0, 0.5), t0, t1}, 1});
    tris.push_back({{Eigen::Vector3d(0, 0, -0.5), b1, b0}, 2});
  }
  return tris;
}

struct TriangleRecord {
  int primitive;
  int face;
  Eigen::Vector3d n;  // unit plane normal in the camera frame (towards the camera side)
  double d;           // plane n . p = d (d < 0: the camera is in front)
};

struct PrimitiveFrame {
  Eigen::Matrix3d R_local_camera;
  Eigen::Vector3d t_local_camera;
  Eigen::Matrix3d R_camera_local;
};

const std::array<std::uint8_t, 4097>& SrgbTable() {
  static const std::array<std::uint8_t, 4097> kTable = [] {
    std::array<std::uint8_t, 4097> t{};
    for (int i = 0; i <= 4096; ++i) {
      const double c = i / 4096.0;
      const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
      t[i] = static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
    return t;
  }();
  return kTable;
}

}  // namespace

std::uint8_t LinearToSrgb8(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return SrgbTable()[static_cast<std::size_t>(c * 4096.0f + 0.5f)];
}

Eigen::Vector3f FaceAlbedo(const Primitive& primitive, int face, double s, double t) {
  return EvalTexture(MakeFaceTexture(primitive, face, 1.0), s, t);
}

RenderedView RenderView(const Scene& scene, const PinholeCamera& camera,
                        const Pose3& T_world_camera) {
  return RenderView(scene, camera, T_world_camera, RenderOptions{});
}

RenderedView RenderView(const Scene& scene, const PinholeCamera& camera,
                        const Pose3& T_world_camera, const RenderOptions& options) {
  std::string error;
  if (!camera.IsValid(&error)) throw InputError("RenderView: camera: " + error);
  if (!(options.near > 0.0)) throw InputError("RenderView: near must be positive");
  if (options.cylinder_segments < 3) throw InputError("RenderView: cylinder_segments must be >= 3");
  const int W = camera.width, H = camera.height;
  const double fx = camera.fx, fy = camera.fy, cx = camera.cx, cy = camera.cy;
  const double near = options.near;

  static const std::vector<LocalTriangle> kBox = UnitBox();
  const std::vector<LocalTriangle> cylinder = UnitCylinder(options.cylinder_segments);
  const std::vector<LocalTriangle> debris_cylinder =
      UnitCylinder(std::max(3, options.debris_cylinder_segments));
  // Side planes of the view frustum through the camera centre (unit inward normals): a point p is
  // inside when -0.5 <= fx x / z + cx <= W - 0.5 and likewise for v.
  std::array<Eigen::Vector3d, 4> frustum{
      Eigen::Vector3d(fx, 0, cx + 0.5), Eigen::Vector3d(-fx, 0, W - 0.5 - cx),
      Eigen::Vector3d(0, fy, cy + 0.5), Eigen::Vector3d(0, -fy, H - 0.5 - cy)};
  for (auto& plane : frustum) plane.normalize();

  const Pose3 T_camera_world = T_world_camera.inverse();
  std::vector<PrimitiveFrame> frames(scene.primitives.size());
  std::vector<TriangleRecord> records;
  records.reserve(4096);
  // Scratch buffers kept per thread: fresh multi-megabyte allocations cost page faults every frame.
  thread_local std::vector<float> zbuf;           // inverse depth, 0 = far
  thread_local std::vector<std::int32_t> tri_at;  // triangle record per pixel, -1 = none
  zbuf.assign(static_cast<std::size_t>(W) * H, 0.0f);
  tri_at.assign(static_cast<std::size_t>(W) * H, -1);

  // Rasterises a convex polygon (camera-frame vertices, all z >= near) of record `id`.
  auto raster = [&](const Eigen::Vector3d* poly, int count, int id, const TriangleRecord& rec) {
    // Inverse depth is affine in the image: 1/z = A u + B v + C.
    const double A = rec.n.x() / (fx * rec.d), B = rec.n.y() / (fy * rec.d);
    const double C = (rec.n.z() - rec.n.x() * cx / fx - rec.n.y() * cy / fy) / rec.d;
    std::array<Eigen::Vector2d, 8> q;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (int i = 0; i < count; ++i) {
      q[i] = {fx * poly[i].x() / poly[i].z() + cx, fy * poly[i].y() / poly[i].z() + cy};
      umin = std::min(umin, q[i].x());
      umax = std::max(umax, q[i].x());
      vmin = std::min(vmin, q[i].y());
      vmax = std::max(vmax, q[i].y());
    }
    const int x0 = std::max(0, static_cast<int>(std::ceil(umin))),
              x1 = std::min(W - 1, static_cast<int>(std::floor(umax)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(vmin))),
              y1 = std::min(H - 1, static_cast<int>(std::floor(vmax)));
    if (x0 > x1 || y0 > y1) return;
    double area = 0.0;
    for (int i = 0; i < count; ++i) {
      const auto& a = q[i];
      const auto& b = q[(i + 1) % count];
      area += a.x() * b.y() - b.x() * a.y();
    }
    if (std::abs(area) < 1e-12) return;
    const double sign = area > 0 ? 1.0 : -1.0;
    // Edge i: e(u, v) = sign * ((b - a) x (p - a)) >= 0 inside; e = ea * u + eb * v + ec.
    std::array<double, 8> ea, eb, ec;
    for (int i = 0; i < count; ++i) {
      const auto& a = q[i];
      const auto& b = q[(i + 1) % count];
      ea[i] = -sign * (b.y() - a.y());
      eb[i] = sign * (b.x() - a.x());
      ec[i] = -(ea[i] * a.x() + eb[i] * a.y());
    }
    constexpr double kEps = 1e-9;
    for (int y = y0; y <= y1; ++y) {
      double lo = x0, hi = x1;
      bool empty = false;
      for (int i = 0; i < count && !empty; ++i) {
        const double w0 = eb[i] * y + ec[i];
        if (ea[i] > 0)
          lo = std::max(lo, std::ceil(-w0 / ea[i] - kEps));
        else if (ea[i] < 0)
          hi = std::min(hi, std::floor(-w0 / ea[i] + kEps));
        else if (w0 < -kEps)
          empty = true;
      }
      if (empty || lo > hi) continue;
      const int xa = static_cast<int>(lo), xb = static_cast<int>(hi);
      float* zrow = zbuf.data() + static_cast<std::size_t>(y) * W;
      std::int32_t* trow = tri_at.data() + static_cast<std::size_t>(y) * W;
      const double row = B * y + C;
      for (int x = xa; x <= xb; ++x) {
        const float iz = static_cast<float>(A * x + row);
        if (iz > zrow[x]) {
          zrow[x] = iz;
          trow[x] = id;
        }
      }
    }
  };

  for (std::size_t pi = 0; pi < scene.primitives.size(); ++pi) {
    const Primitive& prim = scene.primitives[pi];
    const Pose3 T_camera_local = T_camera_world * prim.T_world_primitive;
    const Eigen::Matrix3d R = T_camera_local.rotation_matrix();
    const Eigen::Vector3d t = T_camera_local.translation;
    frames[pi].R_camera_local = R;
    frames[pi].R_local_camera = R.transpose();
    frames[pi].t_local_camera = -(R.transpose() * t);
    // Quick reject: the bounding sphere entirely behind the near plane or outside the frustum.
    const double radius = 0.5 * prim.size.norm();
    if (t.z() + radius < near) continue;
    bool outside = false;
    for (const Eigen::Vector3d& plane : frustum) outside = outside || plane.dot(t) < -radius;
    if (outside) continue;
    const auto& tris = prim.kind == PrimitiveKind::kBox
                           ? kBox
                           : (prim.role == "debris" ? debris_cylinder : cylinder);
    const Eigen::Vector3d scale = prim.size;
    for (const LocalTriangle& lt : tris) {
      Eigen::Vector3d p[3];
      for (int k = 0; k < 3; ++k) p[k] = R * lt.v[k].cwiseProduct(scale) + t;
      Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
      const double len = n.norm();
      if (!(len > 0)) continue;
      n /= len;
      const double d = n.dot(p[0]);
      if (!(d < -1e-12)) continue;  // back-facing or edge-on
      const bool in0 = p[0].z() >= near, in1 = p[1].z() >= near, in2 = p[2].z() >= near;
      if (!in0 && !in1 && !in2) continue;
      const int id = static_cast<int>(records.size());
      records.push_back({static_cast<int>(pi), lt.face, n, d});
      if (in0 && in1 && in2) {
        raster(p, 3, id, records.back());
      } else {  // clip against z = near (Sutherland-Hodgman, one plane)
        Eigen::Vector3d poly[4];
        int m = 0;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d& a = p[k];
          const Eigen::Vector3d& b = p[(k + 1) % 3];
          const bool ia = a.z() >= near, ib = b.z() >= near;
          if (ia) poly[m++] = a;
          if (ia != ib) {
            const double s = (near - a.z()) / (b.z() - a.z());
            poly[m++] = a + s * (b - a);
            poly[m - 1].z() = near;
          }
        }
        if (m >= 3) raster(poly, m, id, records.back());
      }
    }
  }

  RenderedView view;
  // Every pixel of every output is written below (zeros where nothing is hit): no zero fill first.
  view.depth.create(H, W, CV_32FC1);
  if (options.range_and_ids) {
    view.range.create(H, W, CV_32FC1);
    view.object_ids.create(H, W, CV_32SC1);
    view.face_ids.create(H, W, CV_32SC1);
  }
  if (options.shade) {
    view.albedo.create(H, W, CV_32FC3);
    view.normal_camera.create(H, W, CV_32FC3);
    view.color.create(H, W, CV_8UC3);
  }
  // Face textures, made lazily for the faces that are actually visible.
  std::vector<std::vector<FaceTexture>> textures(scene.primitives.size());
  Eigen::Vector3d light = T_camera_world.rotation * scene.light_direction_world;
  if (light.norm() > 0) light.normalize();
  const float ambient = static_cast<float>(scene.ambient);
  const auto& srgb = SrgbTable();
  thread_local std::vector<double> z_row;  // the pixel's depth in double, 0 = nothing hit
  z_row.resize(static_cast<std::size_t>(W));

  for (int y = 0; y < H; ++y) {
    float* drow = view.depth.ptr<float>(y);
    float* rrow = options.range_and_ids ? view.range.ptr<float>(y) : nullptr;
    std::int32_t* orow = options.range_and_ids ? view.object_ids.ptr<std::int32_t>(y) : nullptr;
    std::int32_t* frow = options.range_and_ids ? view.face_ids.ptr<std::int32_t>(y) : nullptr;
    const std::int32_t* trow = tri_at.data() + static_cast<std::size_t>(y) * W;
    const double ry = (y - cy) / fy;
    // Geometry first, in its own loop: the division and the square root of every pixel are
    // independent of each other, which the shading's long loop body kept from overlapping.
    for (int x = 0; x < W; ++x) {
      const int id = trow[x];
      double z = 0.0;
      if (id >= 0) {
        const TriangleRecord& rec = records[id];
        const Eigen::Vector3d ray((x - cx) / fx, ry, 1.0);
        const double denom = rec.n.dot(ray);
        if (denom < 0) z = rec.d / denom;
      }
      z_row[x] = z;
      drow[x] = static_cast<float>(z);
      if (!options.range_and_ids) continue;
      if (z == 0.0) {
        rrow[x] = 0.0f;
        orow[x] = frow[x] = 0;
        continue;
      }
      const TriangleRecord& rec = records[id];
      const Eigen::Vector3d ray((x - cx) / fx, ry, 1.0);
      rrow[x] = static_cast<float>((ray * z).norm());
      const Primitive& prim = scene.primitives[rec.primitive];
      orow[x] = prim.object_id;
      frow[x] = prim.FaceId(rec.face);
    }
    if (!options.shade) continue;
    cv::Vec3f* arow = view.albedo.ptr<cv::Vec3f>(y);
    cv::Vec3f* nrow = view.normal_camera.ptr<cv::Vec3f>(y);
    cv::Vec3b* crow = view.color.ptr<cv::Vec3b>(y);
    for (int x = 0; x < W; ++x) {
      const double z = z_row[x];
      if (z == 0.0) {
        arow[x] = nrow[x] = cv::Vec3f(0.0f, 0.0f, 0.0f);
        crow[x] = cv::Vec3b(0, 0, 0);
        continue;
      }
      const TriangleRecord& rec = records[trow[x]];
      const Eigen::Vector3d ray((x - cx) / fx, ry, 1.0);
      const Eigen::Vector3d pc = ray * z;
      const Primitive& prim = scene.primitives[rec.primitive];
      const PrimitiveFrame& pf = frames[rec.primitive];
      const Eigen::Vector3d pl = pf.R_local_camera * pc + pf.t_local_camera;
      double s = 0, t = 0;
      Eigen::Vector3d normal = rec.n;  // outward = towards the camera
      if (prim.kind == PrimitiveKind::kBox) {
        switch (rec.face) {
          case 0:
          case 1:
            s = pl.y();
            t = pl.z();
            break;
          case 2:
          case 3:
            s = pl.x();
            t = pl.z();
            break;
          default:
            s = pl.x();
            t = pl.y();
            break;
        }
      } else if (rec.face == 0) {
        const double radius = 0.5 * prim.size.x();
        s = radius * std::atan2(pl.y(), pl.x());
        t = pl.z();
        const Eigen::Vector3d radial(pl.x(), pl.y(), 0.0);
        if (radial.norm() > 0) {
          Eigen::Vector3d nc = pf.R_camera_local * radial.normalized();
          if (nc.dot(pc) > 0) nc = -nc;
          normal = nc;
        }
      } else {
        s = pl.x();
        t = pl.y();
      }
      auto& tex = textures[rec.primitive];
      if (tex.empty())
        for (int f = 0; f < prim.FaceCount(); ++f)
          tex.push_back(MakeFaceTexture(prim, f, scene.texture_contrast));
      const Eigen::Vector3f albedo = EvalTexture(tex[rec.face], s, t);
      const float lambert =
          static_cast<float>(std::max(0.0, -normal.dot(light)));  // light travels along `light`
      const float shade = ambient + (1.0f - ambient) * lambert;
      arow[x] = cv::Vec3f(albedo.x(), albedo.y(), albedo.z());
      nrow[x] = cv::Vec3f(static_cast<float>(normal.x()), static_cast<float>(normal.y()),
                          static_cast<float>(normal.z()));
      cv::Vec3b& c = crow[x];
      for (int k = 0; k < 3; ++k) {
        const float v = std::min(1.0f, albedo[2 - k] * shade);
        c[k] = srgb[static_cast<std::size_t>(v * 4096.0f + 0.5f)];
      }
    }
  }
  return view;
}

}  // namespace cairn::synthetic
