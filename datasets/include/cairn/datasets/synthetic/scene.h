#pragma once
// Synthetic USAR-like rubble scenes: the project's embedded default data. A scene is a list of
// primitives (floor, walls, slabs, boxes, cylinders, debris), each face with its own colour and
// procedural texture, lit by a directional light plus ambient. Deterministic from a seed.
// Scene files are small JSON documents (datasets/synthetic/*.json).
//
// Geometry of a generated scene (world frame: z up, metres; h = room_size / 2):
//  - floor: the top face of a slab at z = 0 covering [-h, h]^2; four walls (0.1 m thick, 2.5 m
//    high) whose inner faces are at x = +-h and y = +-h;
//  - a rubble band along the walls: every point within 1.0 m of a wall (boxes <= 0.45 m high,
//    slabs leaning on boxes, lying cylinders, most of the debris);
//  - a free corridor ring 1.0 - 1.6 m from the walls (no object reaches into it): the default
//    trajectories (trajectories.h) drive along it, 1.1 m from the walls, the camera at 1.05 m
//    height looking down and outwards at the band;
//  - a central pile beyond 1.6 m from the walls (taller boxes, standing drums, leaning slabs).

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/graph/pose.h"

namespace cairn::synthetic {

// Deterministic random numbers: std::mt19937_64 with our own uniform and normal transforms, so a
// seed gives the same numbers with every standard library (std::*_distribution are not portable).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [lo, hi] (inclusive).
  int UniformInt(int lo, int hi);
  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Mixes two 64-bit values into a well-spread seed (splitmix64 finaliser), e.g. (seed, frame).
std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b);

enum class PrimitiveKind { kBox, kCylinder };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  std::string role;         // "floor", "wall", "slab", "box", "cylinder", "debris"
  Pose3 T_world_primitive;  // primitive frame: box centred at origin; cylinder axis = z
  Eigen::Vector3d size{1, 1,
                       1};     // box: full extents x, y, z; cylinder: (diameter, diameter, height)
  std::int32_t object_id = 0;  // > 0, unique per primitive
  // One colour (linear RGB in [0, 1]) and texture per face: box 6 faces (+x, -x, +y, -y, +z, -z),
  // cylinder 3 (side, top, bottom). face_ids are object_id * 16 + face index.
  // The texture seed selects the procedural texture (value noise / checker / speckle, see
  // renderer.h FaceAlbedo) and its parameters.
  std::vector<Eigen::Vector3d> face_colors;
  std::vector<std::uint32_t> face_texture_seeds;
  // Every face one flat colour: no pattern, no grain (a painted wall with nothing to detect; the
  // texture seeds are kept but not used).
  bool textureless = false;

  int FaceCount() const { return kind == PrimitiveKind::kBox ? 6 : 3; }
  std::int32_t FaceId(int face) const { return object_id * 16 + face; }
};

struct SceneOptions {
  std::uint64_t seed = 1;
  double room_size = 6.0;  // metres, square room (>= 4)
  int boxes = 90;
  int cylinders = 16;
  int slabs = 14;
  int debris = 1200;  // small pieces, 2-15 cm (most in heaps around the larger ones)
};

struct Scene {
  std::vector<Primitive> primitives;
  Eigen::Vector3d light_direction_world{0.3, -0.5, -0.8};  // direction the light travels
  double ambient = 0.35;
  // How strongly every face's texture departs from its colour, in [0, 1]: 1 = the full procedural
  // textures (made for keypoints on rubble), lower = painted or printed surfaces with regions of
  // nearly uniform colour (what seed 003's faces need), 0 = plain colours with no texture.
  double texture_contrast = 1.0;
  std::uint64_t seed = 1;
  // Set by GenerateRubbleScene: the options it was generated from. WriteSceneJson then writes the
  // compact {"generator": {...}} form (plus any primitives appended after the generated ones);
  // reset it to write every primitive explicitly.
  std::optional<SceneOptions> generator;
  std::size_t generated_primitives = 0;  // how many leading primitives the generator made
  double room_size = 6.0;                // metres (for trajectories; 0 = unknown)
};

// Generates the scene described above. Throws InputError for counts < 0 or room_size < 4.
Scene GenerateRubbleScene(const SceneOptions& options);

// Scene JSON (all keys optional except that a scene needs "generator" or "primitives"):
//   {
//     "generator": {"seed": 1, "room_size": 6.0, "boxes": 90, "cylinders": 16, "slabs": 14,
//                   "debris": 1200},
//     "light_direction": [0.3, -0.5, -0.8], "ambient": 0.35, "texture_contrast": 1.0,
//     "primitives": [ {"kind": "box" | "cylinder", "role": "box", "position": [x, y, z],
//                      "rotation_vector": [rx, ry, rz]  (or "quaternion": [qx, qy, qz, qw]),
//                      "size": [sx, sy, sz], "object_id": 7,
//                      "face_colors": [[r, g, b], ...], "texture_seeds": [s, ...],
//                      "textureless": false}, ... ]
//   }
// "generator" generates a rubble scene; "primitives" are appended after it (object ids default to
// the next free id; colours and texture seeds default to values derived from the id).
Scene ReadSceneJson(const std::string& path);  // throws InputError naming the file and field
Scene ParseSceneJson(const std::string& text, const std::string& name);
void WriteSceneJson(const std::string& path, const Scene& scene);
std::string SceneJsonText(const Scene& scene);

}  // namespace cairn::synthetic
