#pragma once
// Configuration reasoning over matched faces (seed 003 Sect. 4, which names it and leaves it
// unbuilt): two face correspondences are consistent when the two faces of the query and their
// partners in the place agree in the rigid invariants (centroid distance, angle between the
// normals, each normal against the baseline between the centroids). The largest mutually
// consistent set is a maximum clique of the consistency graph (igraph), as Pairwise Consistency
// Maximisation does for loop edges; its faces give a first transform (Eigen's Umeyama). One
// correspondence alone also gives one (the seed: one good pair is enough), up to the half-turn the
// orientation histogram cannot tell; verification then does not gate the keypoints by it.
#include <optional>
#include <vector>

#include "cairn/graph/pose.h"
#include "cairn/loop_closure/place.h"
#include "cairn/loop_closure/place_database.h"

namespace cairn {

struct FaceConfigurationOptions {
  // Centroid distances agree within absolute + relative * distance (metres, share): partial
  // views move a face's centroid.
  double distance_tolerance_m = 0.08;
  double distance_tolerance_relative = 0.15;
  double normal_angle_tolerance_deg = 15.0;    // between the two normals of each side
  double baseline_angle_tolerance_deg = 20.0;  // normal against baseline, when the centroids are
  double min_baseline_m = 0.15;                // at least this far apart
  int min_consistent_faces = 2;  // below it only a distinctive single pair is accepted
  // A single consistent face still proposes its transform when its combined disparity is at most
  // this (0.3 takes every correspondence CompareFaces accepts with its default limits); the
  // keypoints then confirm it or not (loop_verification.h). Lower = only distinctive faces.
  double single_face_max_combined = 0.3;
};

struct FaceConfiguration {
  // The largest consistent set of correspondences (one per query face and per place face).
  std::vector<FaceCorrespondence> consistent;
  // T_place_query from the consistent faces' centroids and normals (and, for a single face, its
  // in-plane direction); absent when the set is too small or not distinctive.
  std::optional<Pose3> T_place_query;
  bool single_face = false;  // the transform came from one face (ambiguous by a half-turn)
};

/// Consistent correspondences between `query` and `place` among `correspondences`.
FaceConfiguration ReasonAboutConfiguration(const Place& query, const Place& place,
                                           const std::vector<FaceCorrespondence>& correspondences,
                                           const FaceConfigurationOptions& options = {});

/// Whether two correspondences agree in the rigid invariants (exposed for tests).
bool ConsistentPair(const LandmarkFace& query_a, const LandmarkFace& place_a,
                    const LandmarkFace& query_b, const LandmarkFace& place_b,
                    const FaceConfigurationOptions& options = {});

}  // namespace cairn
