#pragma once
// Which faces of two keyframes may be the same physical face: the combined colour and shape
// evidence of seed 003 Sect. 2.3 (the seed: neither alone is enough), with the faces' size as a
// third invariant; and the point in signature space by which the place database finds
// candidates (place_database.h).
#include <array>

#include "cairn/loop_closure/colour.h"
#include "cairn/loop_closure/landmark_face.h"
#include "cairn/loop_closure/shape_signature.h"

namespace cairn {

struct FaceMatchOptions {
  ColourMetric colour_metric = ColourMetric::kLab;
  double max_colour_disparity = 0.15;  // in [0, 1]: Lab Delta E 15
  double max_shape_disparity = 0.4;    // in [0, 1]
  // Longer sides (and shorter sides) within this ratio, >= 1; not checked when either face
  // touches the image border on more than `truncated_border_fraction` of its boundary (its extent
  // is then the image's, not the face's).
  double max_extent_ratio = 1.6;
  double truncated_border_fraction = 0.05;
  double colour_weight = 0.5;  // combined = w colour + (1 - w) shape, w in [0, 1]
};

/// The evidence that two faces are one: the disparities, the in-plane rotation of `b` against
/// `a` (CompareShapes), and whether every test passed.
struct FaceMatch {
  double colour = 1.0;
  double shape = 1.0;
  double combined = 1.0;
  double rotation_rad = 0.0;
  bool extent_ok = false;
  bool accepted = false;
};

FaceMatch CompareFaces(const LandmarkFace& a, const LandmarkFace& b,
                       const FaceMatchOptions& options = {});

/// A face's point in signature space, for nearest-neighbour search: CIELab / 20 (3), the log
/// of the two extents / log(1.6) (2), and the magnitudes of the shape histogram's first four
/// circular harmonics over its total (invariant to in-plane rotation) / 0.25 (4). Unit distance
/// per coordinate is about one tolerance of FaceMatchOptions.
constexpr int kFaceSignatureSize = 9;
std::array<float, kFaceSignatureSize> FaceSignature(const LandmarkFace& face);

}  // namespace cairn
