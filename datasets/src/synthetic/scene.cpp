// Over 400 lines: scene generation and its JSON format share the primitives.
// Rubble-scene generation and the scene JSON format (synthetic/scene.h).

#include "cairn/datasets/synthetic/scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cairn/graph/error.h"

namespace cairn::synthetic {

int Rng::UniformInt(int lo, int hi) {
  if (hi <= lo) return lo;
  const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
  return lo + static_cast<int>(NextU64() % span);  // modulo bias is < 2^-40 for small spans
}

double Rng::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = Uniform();
  while (u1 <= 0.0) u1 = Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {

constexpr double kBandDepth = 1.0;     // rubble band: within this distance of a wall
constexpr double kCentreOffset = 1.6;  // central pile: beyond this distance from every wall
constexpr double kBandMaxHeight = 0.45;

double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// HSV (h in [0, 1)) -> linear RGB.
Eigen::Vector3d HsvToLinear(double h, double s, double v) {
  const double hh = std::fmod(h, 1.0) * 6.0;
  const int sector = static_cast<int>(hh) % 6;
  const double f = hh - std::floor(hh);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0:
      r = v;
      g = t;
      b = p;
      break;
    case 1:
      r = q;
      g = v;
      b = p;
      break;
    case 2:
      r = p;
      g = v;
      b = t;
      break;
    case 3:
      r = p;
      g = q;
      b = v;
      break;
    case 4:
      r = t;
      g = p;
      b = v;
      break;
    default:
      r = v;
      g = p;
      b = q;
      break;
  }
  return {SrgbToLinear(r), SrgbToLinear(g), SrgbToLinear(b)};
}

Eigen::Vector3d VividColor(Rng& rng) {
  return HsvToLinear(rng.Uniform(), rng.Uniform(0.55, 1.0), rng.Uniform(0.55, 1.0));
}

Eigen::Quaterniond RotZ(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
}
Eigen::Quaterniond RotY(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond RotX(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
}

// Colours and texture seeds for every face, derived from `rng`.
void Decorate(Primitive& p, Rng& rng, const std::function<Eigen::Vector3d(Rng&)>& color) {
  p.face_colors.clear();
  p.face_texture_seeds.clear();
  for (int f = 0; f < p.FaceCount(); ++f) {
    p.face_colors.push_back(color(rng));
    p.face_texture_seeds.push_back(static_cast<std::uint32_t>(rng.NextU64() >> 32));
  }
}

// Sample points of the primitive's footprint (bounding-box corners, edge midpoints, centre).
std::vector<Eigen::Vector3d> Footprint(const Primitive& p) {
  Eigen::Vector3d half = 0.5 * p.size;
  std::vector<Eigen::Vector3d> points;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; k += 2)
        points.push_back(p.T_world_primitive *
                         Eigen::Vector3d(i * half.x(), j * half.y(), k * half.z()));
  return points;
}

struct Layout {
  double h;  // half room size
  double WallOffset(double x, double y) const { return h - std::max(std::abs(x), std::abs(y)); }
  bool InBand(const Primitive& p, double max_height) const {
    for (const auto& q : Footprint(p)) {
      const double o = WallOffset(q.x(), q.y());
      if (o < 0.01 || o > kBandDepth || q.z() > max_height) return false;
    }
    return true;
  }
  bool InCentre(const Primitive& p) const {
    for (const auto& q : Footprint(p))
      if (WallOffset(q.x(), q.y()) < kCentreOffset) return false;
    return true;
  }
  // A random point in the band (uniform over the square ring) or in the centre square.
  Eigen::Vector2d BandPoint(Rng& rng) const {
    const int side = rng.UniformInt(0, 3);
    const double t = rng.Uniform(-h, h);
    const double o = rng.Uniform(0.02, kBandDepth);
    switch (side) {
      case 0:
        return {t, -h + o};
      case 1:
        return {h - o, t};
      case 2:
        return {t, h - o};
      default:
        return {-h + o, t};
    }
  }
  Eigen::Vector2d CentrePoint(Rng& rng) const {
    const double c = h - kCentreOffset;
    return {rng.Uniform(-c, c), rng.Uniform(-c, c)};
  }
  // Direction from a band point towards its nearest wall.
  Eigen::Vector2d TowardsWall(const Eigen::Vector2d& q) const {
    if (std::abs(q.x()) > std::abs(q.y())) return {q.x() > 0 ? 1.0 : -1.0, 0.0};
    return {0.0, q.y() > 0 ? 1.0 : -1.0};
  }
};

Primitive MakeBox(const std::string& role, const Eigen::Vector3d& centre,
                  const Eigen::Quaterniond& q, const Eigen::Vector3d& size) {
  Primitive p;
  p.kind = PrimitiveKind::kBox;
  p.role = role;
  p.T_world_primitive = Pose3(q, centre);
  p.size = size;
  return p;
}

}  // namespace

Scene GenerateRubbleScene(const SceneOptions& options) {
  if (!(options.room_size >= 4.0) || !(options.room_size <= 100.0))
    throw InputError("scene generator: room_size must be in [4, 100] m (got " +
                     std::to_string(options.room_size) + ")");
  for (const auto& [name, count] : {std::pair<const char*, int>{"boxes", options.boxes},
                                    {"cylinders", options.cylinders},
                                    {"slabs", options.slabs},
                                    {"debris", options.debris}}) {
    if (count < 0 || count > 100000)
      throw InputError(std::string("scene generator: ") + name + " must be in [0, 100000] (got " +
                       std::to_string(count) + ")");
  }
  Scene scene;
  scene.seed = options.seed;
  scene.room_size = options.room_size;
  scene.generator = options;
  Rng rng(MixSeed(options.seed, 0x5CE4E));
  const Layout layout{options.room_size / 2};
  const double h = layout.h;
  std::int32_t next_id = 1;
  auto add = [&](Primitive p, const std::function<Eigen::Vector3d(Rng&)>& color) {
    p.object_id = next_id++;
    Decorate(p, rng, color);
    scene.primitives.push_back(std::move(p));
  };
  auto vivid = [](Rng& r) { return VividColor(r); };
  auto concrete = [](Rng& r) {
    return HsvToLinear(r.Uniform(0.05, 0.15), r.Uniform(0.1, 0.35), r.Uniform(0.45, 0.7));
  };
  auto plaster = [](Rng& r) {
    return HsvToLinear(r.Uniform(), r.Uniform(0.25, 0.6), r.Uniform(0.6, 0.9));
  };

  // Floor and walls.
  add(MakeBox("floor", {0, 0, -0.05}, Eigen::Quaterniond::Identity(),
              {2 * h + 0.2, 2 * h + 0.2, 0.1}),
      concrete);
  const double wall_height = 2.5;
  add(MakeBox("wall", {0, -h - 0.05, wall_height / 2}, Eigen::Quaterniond::Identity(),
              {2 * h + 0.2, 0.1, wall_height}),
      plaster);
  add(MakeBox("wall", {h + 0.05, 0, wall_height / 2}, Eigen::Quaterniond::Identity(),
              {0.1, 2 * h + 0.2, wall_height}),
      plaster);
  add(MakeBox("wall", {0, h + 0.05, wall_height / 2}, Eigen::Quaterniond::Identity(),
              {2 * h + 0.2, 0.1, wall_height}),
      plaster);
  add(MakeBox("wall", {-h - 0.05, 0, wall_height / 2}, Eigen::Quaterniond::Identity(),
              {0.1, 2 * h + 0.2, wall_height}),
      plaster);

  constexpr int kTries = 60;
  // Slabs leaning on boxes: the slab's lower edge on the floor, its upper edge on the box.
  for (int i = 0; i < options.slabs; ++i) {
    const bool centre = rng.Uniform() < 0.25;
    for (int attempt = 0; attempt < kTries; ++attempt) {
      const double box_h = centre ? rng.Uniform(0.25, 0.6) : rng.Uniform(0.14, 0.3);
      const Eigen::Vector3d box_size(rng.Uniform(0.18, 0.35), rng.Uniform(0.25, 0.45), box_h);
      const double length = centre ? rng.Uniform(0.6, 1.1) : rng.Uniform(0.45, 0.7);
      const double width = rng.Uniform(0.3, 0.6);
      const double thick = rng.Uniform(0.03, 0.06);
      const double alpha = std::asin(std::min(0.95, box_h / length));
      Eigen::Vector2d base = centre ? layout.CentrePoint(rng) : layout.BandPoint(rng);
      Eigen::Vector2d dir2 = centre ? Eigen::Vector2d(1, 0) : layout.TowardsWall(base);
      const double yaw = std::atan2(dir2.y(), dir2.x()) +
                         (centre ? rng.Uniform(-M_PI, M_PI) : rng.Uniform(-0.6, 0.6));
      const Eigen::Vector3d d(std::cos(yaw), std::sin(yaw), 0);
      const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d b(base.x(), base.y(), 0);
      const Eigen::Vector3d slope = std::cos(alpha) * d + std::sin(alpha) * up;
      const Eigen::Vector3d normal = -std::sin(alpha) * d + std::cos(alpha) * up;
      Primitive slab = MakeBox("slab", b + 0.5 * length * slope + 0.5 * thick * normal - 0.01 * up,
                               RotZ(yaw) * RotY(-alpha), {length, width, thick});
      const Eigen::Vector3d box_centre =
          b + (length * std::cos(alpha) + 0.5 * box_size.x() - 0.06) * d + 0.5 * box_h * up;
      Primitive support =
          MakeBox("box", box_centre, RotZ(yaw + rng.Uniform(-0.15, 0.15)), box_size);
      const bool ok =
          centre ? (layout.InCentre(slab) && layout.InCentre(support))
                 : (layout.InBand(slab, kBandMaxHeight) && layout.InBand(support, kBandMaxHeight));
      if (!ok) continue;
      add(support, vivid);
      add(slab, vivid);
      break;
    }
  }
  // Boxes: 60 % low ones in the band, the rest (up to 0.9 m) in the central pile, some stacked.
  for (int i = 0; i < options.boxes; ++i) {
    const bool centre = rng.Uniform() < 0.4;
    for (int attempt = 0; attempt < kTries; ++attempt) {
      Eigen::Vector3d size(rng.Uniform(0.12, centre ? 0.8 : 0.5),
                           rng.Uniform(0.12, centre ? 0.8 : 0.5),
                           centre ? rng.Uniform(0.15, 0.9) : rng.Uniform(0.08, 0.4));
      const Eigen::Vector2d q = centre ? layout.CentrePoint(rng) : layout.BandPoint(rng);
      const Eigen::Quaterniond rot = RotZ(rng.Uniform(-M_PI, M_PI)) *
                                     RotX(rng.Uniform(-0.12, 0.12)) *
                                     RotY(rng.Uniform(-0.12, 0.12));
      Primitive box = MakeBox("box", {q.x(), q.y(), 0.5 * size.z() - 0.02}, rot, size);
      if (!(centre ? layout.InCentre(box) : layout.InBand(box, kBandMaxHeight))) continue;
      add(box, vivid);
      if (centre && rng.Uniform() < 0.3) {  // a smaller box on top
        const Eigen::Vector3d top(size.x() * rng.Uniform(0.4, 0.8),
                                  size.y() * rng.Uniform(0.4, 0.8), rng.Uniform(0.1, 0.3));
        Primitive stacked = MakeBox(
            "box",
            box.T_world_primitive * Eigen::Vector3d(0, 0, 0.5 * size.z() + 0.5 * top.z() - 0.01),
            rot * RotZ(rng.Uniform(-0.5, 0.5)), top);
        if (layout.InCentre(stacked)) add(stacked, vivid);
      }
      break;
    }
  }
  // Cylinders: pipes lying in the band, drums standing in the centre (short ones in the band).
  for (int i = 0; i < options.cylinders; ++i) {
    const bool lying = rng.Uniform() < 0.5;
    for (int attempt = 0; attempt < kTries; ++attempt) {
      Primitive c;
      c.kind = PrimitiveKind::kCylinder;
      c.role = "cylinder";
      bool ok = false;
      if (lying) {
        const double dia = rng.Uniform(0.06, 0.3), len = rng.Uniform(0.3, 0.8);
        c.size = {dia, dia, len};
        const Eigen::Vector2d q = layout.BandPoint(rng);
        c.T_world_primitive = Pose3(RotZ(rng.Uniform(-M_PI, M_PI)) * RotY(M_PI / 2),
                                    {q.x(), q.y(), 0.5 * dia - 0.005});
        ok = layout.InBand(c, kBandMaxHeight);
      } else {
        const bool centre = rng.Uniform() < 0.6;
        const double dia = rng.Uniform(0.2, 0.6),
                     height = centre ? rng.Uniform(0.4, 0.9) : rng.Uniform(0.15, 0.42);
        c.size = {dia, dia, height};
        const Eigen::Vector2d q = centre ? layout.CentrePoint(rng) : layout.BandPoint(rng);
        c.T_world_primitive =
            Pose3(RotZ(rng.Uniform(-M_PI, M_PI)), {q.x(), q.y(), 0.5 * height - 0.005});
        ok = centre ? layout.InCentre(c) : layout.InBand(c, kBandMaxHeight);
      }
      if (!ok) continue;
      add(c, vivid);
      break;
    }
  }
  // Debris: chips, bricks and rods of 2-15 cm, randomly oriented and half sunk into the floor.
  for (int i = 0; i < options.debris; ++i) {
    const bool centre = rng.Uniform() < 0.15;
    for (int attempt = 0; attempt < kTries; ++attempt) {
      Primitive p;
      const double shape = rng.Uniform();
      const double big = rng.Uniform(0.02, 0.15);
      if (shape < 0.8) {
        p.kind = PrimitiveKind::kBox;
        p.size = {big, big * rng.Uniform(0.3, 1.0), big * rng.Uniform(0.15, 0.8)};
      } else {
        p.kind = PrimitiveKind::kCylinder;
        const double dia = std::max(0.012, big * rng.Uniform(0.1, 0.4));
        p.size = {dia, dia, big};
      }
      p.role = "debris";
      Eigen::Vector2d q = centre ? layout.CentrePoint(rng) : layout.BandPoint(rng);
      // Two pieces in three lie in heaps around an earlier object.
      if (!centre && scene.primitives.size() > 5 && rng.Uniform() < 0.67) {
        const auto& anchor = scene.primitives[static_cast<std::size_t>(
            rng.UniformInt(5, static_cast<int>(scene.primitives.size()) - 1))];
        const double spread = 0.5 * std::max(anchor.size.x(), anchor.size.y()) + 0.15;
        q = anchor.T_world_primitive.translation.head<2>() +
            Eigen::Vector2d(rng.Normal(0, spread), rng.Normal(0, spread));
      }
      const Eigen::Quaterniond rot = RotZ(rng.Uniform(-M_PI, M_PI)) * RotX(rng.Uniform(-1.2, 1.2)) *
                                     RotY(rng.Uniform(-1.2, 1.2));
      const double lowest = p.size.minCoeff();
      p.T_world_primitive = Pose3(rot.normalized(), {q.x(), q.y(), 0.25 * lowest});
      if (!(centre ? layout.InCentre(p) : layout.InBand(p, kBandMaxHeight))) continue;
      add(p, vivid);
      break;
    }
  }
  scene.generated_primitives = scene.primitives.size();
  return scene;
}

// ---------------------------------------------------------------------------------------------
// JSON.

namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& name, const std::string& field, const std::string& what) {
  throw InputError(name + ": " + field + ": " + what);
}

double Number(const json& j, const std::string& name, const std::string& field) {
  if (!j.is_number()) Fail(name, field, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(name, field, "must be finite");
  return v;
}

std::int64_t Integer(const json& j, const std::string& name, const std::string& field,
                     std::int64_t lo, std::int64_t hi) {
  if (!j.is_number_integer() && !j.is_number_unsigned()) Fail(name, field, "must be an integer");
  if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    Fail(name, field, "must be at most " + std::to_string(hi));
  const std::int64_t v = j.get<std::int64_t>();
  if (v < lo || v > hi)
    Fail(name, field,
         "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
             std::to_string(v) + ")");
  return v;
}

Eigen::VectorXd Vector(const json& j, const std::string& name, const std::string& field, int n) {
  if (!j.is_array() || static_cast<int>(j.size()) != n)
    Fail(name, field, "must be an array of " + std::to_string(n) + " numbers");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = Number(j[i], name, field + "[" + std::to_string(i) + "]");
  return v;
}

void CheckKeys(const json& j, const std::string& name, const std::string& where,
               std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) Fail(name, where.empty() ? it.key() : where + "." + it.key(), "unknown key");
  }
}

Primitive ParsePrimitive(const json& j, const std::string& name, const std::string& where,
                         std::int32_t default_id) {
  if (!j.is_object()) Fail(name, where, "must be an object");
  CheckKeys(j, name, where,
            {"kind", "role", "position", "rotation_vector", "quaternion", "size", "object_id",
             "face_colors", "texture_seeds", "textureless"});
  Primitive p;
  if (!j.contains("kind") || !j["kind"].is_string())
    Fail(name, where + ".kind", "must be \"box\" or \"cylinder\"");
  const std::string kind = j["kind"].get<std::string>();
  if (kind == "box")
    p.kind = PrimitiveKind::kBox;
  else if (kind == "cylinder")
    p.kind = PrimitiveKind::kCylinder;
  else
    Fail(name, where + ".kind", "must be \"box\" or \"cylinder\" (got \"" + kind + "\")");
  p.role = kind == "box" ? "box" : "cylinder";
  if (j.contains("role")) {
    if (!j["role"].is_string()) Fail(name, where + ".role", "must be a string");
    p.role = j["role"].get<std::string>();
  }
  if (!j.contains("position")) Fail(name, where + ".position", "is required");
  const Eigen::Vector3d position = Vector(j["position"], name, where + ".position", 3);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (j.contains("rotation_vector") && j.contains("quaternion"))
    Fail(name, where, "give either rotation_vector or quaternion, not both");
  if (j.contains("rotation_vector")) {
    const Eigen::Vector3d r = Vector(j["rotation_vector"], name, where + ".rotation_vector", 3);
    q = r.norm() > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(r.norm(), r.normalized())) : q;
  } else if (j.contains("quaternion")) {
    const Eigen::Vector4d v = Vector(j["quaternion"], name, where + ".quaternion", 4);
    if (v.norm() < 1e-12) Fail(name, where + ".quaternion", "must not be zero");
    q = Eigen::Quaterniond(v[3], v[0], v[1], v[2]).normalized();
  }
  p.T_world_primitive = Pose3(q, position);
  if (!j.contains("size")) Fail(name, where + ".size", "is required");
  p.size = Vector(j["size"], name, where + ".size", 3);
  for (int i = 0; i < 3; ++i)
    if (!(p.size[i] > 0)) Fail(name, where + ".size", "must be positive");
  if (p.kind == PrimitiveKind::kCylinder && p.size.x() != p.size.y())
    Fail(name, where + ".size", "a cylinder needs equal x and y (its diameter)");
  p.object_id = default_id;
  if (j.contains("object_id"))
    p.object_id = static_cast<std::int32_t>(
        Integer(j["object_id"], name, where + ".object_id", 1, 100000000));
  Rng rng(MixSeed(0xC0105, static_cast<std::uint64_t>(p.object_id)));
  Decorate(p, rng, [](Rng& r) { return VividColor(r); });
  if (j.contains("face_colors")) {
    const json& c = j["face_colors"];
    if (!c.is_array() || static_cast<int>(c.size()) != p.FaceCount())
      Fail(name, where + ".face_colors",
           "must be an array of " + std::to_string(p.FaceCount()) + " [r, g, b]");
    for (int f = 0; f < p.FaceCount(); ++f) {
      const std::string field = where + ".face_colors[" + std::to_string(f) + "]";
      p.face_colors[f] = Vector(c[f], name, field, 3);
      if (p.face_colors[f].minCoeff() < 0 || p.face_colors[f].maxCoeff() > 1)
        Fail(name, field, "must be in [0, 1]");
    }
  }
  if (j.contains("texture_seeds")) {
    const json& s = j["texture_seeds"];
    if (!s.is_array() || static_cast<int>(s.size()) != p.FaceCount())
      Fail(name, where + ".texture_seeds",
           "must be an array of " + std::to_string(p.FaceCount()) + " integers");
    for (int f = 0; f < p.FaceCount(); ++f)
      p.face_texture_seeds[f] = static_cast<std::uint32_t>(Integer(
          s[f], name, where + ".texture_seeds[" + std::to_string(f) + "]", 0, 4294967295LL));
  }
  if (j.contains("textureless")) {
    if (!j["textureless"].is_boolean()) Fail(name, where + ".textureless", "must be true or false");
    p.textureless = j["textureless"].get<bool>();
  }
  return p;
}

json PrimitiveJson(const Primitive& p) {
  json j;
  j["kind"] = p.kind == PrimitiveKind::kBox ? "box" : "cylinder";
  j["role"] = p.role;
  const auto& t = p.T_world_primitive.translation;
  const auto& q = p.T_world_primitive.rotation;
  j["position"] = {t.x(), t.y(), t.z()};
  j["quaternion"] = {q.x(), q.y(), q.z(), q.w()};
  j["size"] = {p.size.x(), p.size.y(), p.size.z()};
  j["object_id"] = p.object_id;
  json colors = json::array();
  for (const auto& c : p.face_colors) colors.push_back({c.x(), c.y(), c.z()});
  j["face_colors"] = colors;
  j["texture_seeds"] = p.face_texture_seeds;
  if (p.textureless) j["textureless"] = true;
  return j;
}

}  // namespace

Scene ParseSceneJson(const std::string& text, const std::string& name) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(name + ": not valid JSON: " + e.what());
  }
  if (!root.is_object()) throw InputError(name + ": the scene must be a JSON object");
  CheckKeys(root, name, "",
            {"generator", "primitives", "light_direction", "ambient", "texture_contrast", "seed",
             "room_size", "comment"});
  if (!root.contains("generator") && !root.contains("primitives"))
    throw InputError(name + ": a scene needs \"generator\" or \"primitives\"");
  Scene scene;
  scene.room_size = 0.0;
  if (root.contains("generator")) {
    const json& g = root["generator"];
    if (!g.is_object()) Fail(name, "generator", "must be an object");
    CheckKeys(g, name, "generator", {"seed", "room_size", "boxes", "cylinders", "slabs", "debris"});
    SceneOptions o;
    if (g.contains("seed")) {
      if (!g["seed"].is_number_unsigned() &&
          !(g["seed"].is_number_integer() && g["seed"].get<std::int64_t>() >= 0))
        Fail(name, "generator.seed", "must be a non-negative integer");
      o.seed = g["seed"].get<std::uint64_t>();
    }
    if (g.contains("room_size")) {
      o.room_size = Number(g["room_size"], name, "generator.room_size");
      if (o.room_size < 4.0 || o.room_size > 100.0)
        Fail(name, "generator.room_size", "must be in [4, 100] m");
    }
    if (g.contains("boxes"))
      o.boxes = static_cast<int>(Integer(g["boxes"], name, "generator.boxes", 0, 100000));
    if (g.contains("cylinders"))
      o.cylinders =
          static_cast<int>(Integer(g["cylinders"], name, "generator.cylinders", 0, 100000));
    if (g.contains("slabs"))
      o.slabs = static_cast<int>(Integer(g["slabs"], name, "generator.slabs", 0, 100000));
    if (g.contains("debris"))
      o.debris = static_cast<int>(Integer(g["debris"], name, "generator.debris", 0, 100000));
    scene = GenerateRubbleScene(o);
  }
  if (root.contains("seed")) {
    if (!root["seed"].is_number_unsigned() &&
        !(root["seed"].is_number_integer() && root["seed"].get<std::int64_t>() >= 0))
      Fail(name, "seed", "must be a non-negative integer");
    scene.seed = root["seed"].get<std::uint64_t>();
  }
  if (root.contains("room_size")) {
    scene.room_size = Number(root["room_size"], name, "room_size");
    if (scene.room_size < 0) Fail(name, "room_size", "must not be negative");
  }
  if (root.contains("light_direction")) {
    const Eigen::Vector3d l = Vector(root["light_direction"], name, "light_direction", 3);
    if (l.norm() < 1e-9) Fail(name, "light_direction", "must not be zero");
    scene.light_direction_world = l;
  }
  if (root.contains("ambient")) {
    scene.ambient = Number(root["ambient"], name, "ambient");
    if (scene.ambient < 0 || scene.ambient > 1) Fail(name, "ambient", "must be in [0, 1]");
  }
  if (root.contains("texture_contrast")) {
    scene.texture_contrast = Number(root["texture_contrast"], name, "texture_contrast");
    if (!(scene.texture_contrast >= 0 && scene.texture_contrast <= 1))
      Fail(name, "texture_contrast", "must be in [0, 1]");
  }
  if (root.contains("primitives")) {
    const json& prims = root["primitives"];
    if (!prims.is_array()) Fail(name, "primitives", "must be an array");
    std::int32_t next_id = 1;
    for (const auto& p : scene.primitives) next_id = std::max(next_id, p.object_id + 1);
    for (std::size_t i = 0; i < prims.size(); ++i) {
      Primitive p =
          ParsePrimitive(prims[i], name, "primitives[" + std::to_string(i) + "]", next_id);
      for (const auto& other : scene.primitives)
        if (other.object_id == p.object_id)
          Fail(name, "primitives[" + std::to_string(i) + "].object_id",
               "object id " + std::to_string(p.object_id) + " is used twice");
      next_id = std::max(next_id, p.object_id + 1);
      scene.primitives.push_back(std::move(p));
    }
  }
  if (scene.primitives.empty()) throw InputError(name + ": the scene has no primitives");
  return scene;
}

Scene ReadSceneJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseSceneJson(ss.str(), path);
}

std::string SceneJsonText(const Scene& scene) {
  json root;
  std::size_t first_explicit = 0;
  if (scene.generator) {
    const SceneOptions& o = *scene.generator;
    root["generator"] = {{"seed", o.seed},   {"room_size", o.room_size},
                         {"boxes", o.boxes}, {"cylinders", o.cylinders},
                         {"slabs", o.slabs}, {"debris", o.debris}};
    first_explicit = std::min(scene.generated_primitives, scene.primitives.size());
  }
  root["seed"] = scene.seed;
  if (scene.room_size > 0) root["room_size"] = scene.room_size;
  const auto& l = scene.light_direction_world;
  root["light_direction"] = {l.x(), l.y(), l.z()};
  root["ambient"] = scene.ambient;
  if (scene.texture_contrast != 1.0) root["texture_contrast"] = scene.texture_contrast;
  if (!scene.generator || first_explicit < scene.primitives.size()) {
    json prims = json::array();
    for (std::size_t i = first_explicit; i < scene.primitives.size(); ++i)
      prims.push_back(PrimitiveJson(scene.primitives[i]));
    root["primitives"] = prims;
  }
  return root.dump(2) + "\n";
}

void WriteSceneJson(const std::string& path, const Scene& scene) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot write scene file");
  out << SceneJsonText(scene);
  if (!out) throw InputError(path + ": error while writing scene file");
}

}  // namespace cairn::synthetic
