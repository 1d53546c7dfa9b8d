#pragma once
// Geometric verification of a loop candidate: the keypoints of the two keyframes matched by
// descriptor (ratio test), kept when they agree with the faces' transform (when the faces gave
// one from two or more consistent faces), OpenGV's three-point RANSAC on them, the faces checked
// against RANSAC's pose, then the frontend's point-to-plane ICP of the query's depth cloud onto
// the place's. Accepted on inliers, ICP residual and overlap; the result is a loop constraint.
#include <optional>
#include <string>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/icp.h"
#include "cairn/frontend/rigid_ransac.h"
#include "cairn/graph/constraint.h"
#include "cairn/loop_closure/face_configuration.h"
#include "cairn/loop_closure/place.h"

namespace cairn {

/// The ICP settings verification uses by default: d_max 5 cm, Huber weights, depth-noise
/// weighting (as the odometry's).
IcpOptions VerificationIcpOptions();

struct LoopVerificationOptions {
  float ratio = 0.8F;        // descriptor ratio test
  double face_gate_m = 1.0;  // keypoint pairs farther apart under the faces' transform: out
  RigidRansacOptions ransac{0.03, 1000, 0.999, 20, 1};
  int min_inliers = 20;  // RANSAC inliers to go on
  // The consistent faces under RANSAC's pose: normals within face_agreement_deg of their
  // partners', centroids within face_plane_distance_m of the partners' planes and within
  // face_agreement_m of their centroids (truncated_face_agreement_m when either face touches the
  // image border: its visible centroid moves with the view); at least min_agreeing_faces of them
  // (capped by their number).
  double face_agreement_m = 0.25;
  double truncated_face_agreement_m = 1.0;
  double face_plane_distance_m = 0.1;
  double face_agreement_deg = 20.0;
  double truncated_border_fraction = 0.05;
  int min_agreeing_faces = 1;
  IcpOptions icp = VerificationIcpOptions();
  double max_icp_rmse_m = 0.015;
  double min_overlap = 0.3;  // share of the query's cloud with an ICP correspondence
};

struct LoopVerification {
  bool accepted = false;
  // Why not ("" when accepted), one of a few fixed reasons ("too few keypoint matches", "ransac
  // failed", "keypoints disagree with the faces", "no depth cloud", "icp failed", "icp residual
  // too large", "too little overlap"), and the details (the estimator's message, counts).
  std::string rejection;
  std::string detail;
  int keypoint_matches = 0;  // after the face gate
  int inliers = 0;           // RANSAC's
  int agreeing_faces = 0;
  double icp_rmse_m = 0.0;
  double overlap = 0.0;
  // T_place_query (place point = T * query point) and its information (ICP's), when accepted.
  std::optional<Constraint3> constraint;  // from = place keyframe, to = query keyframe, kind loop
  double score = 0.0;                     // for ranking and precision-recall: RANSAC's inliers
  double match_ms = 0.0, ransac_ms = 0.0, icp_ms = 0.0;  // the steps' wall times
};

/// `place_index` (optional): a DescriptorIndex over the place's keypoints with depth
/// (PlaceKeypointIndex), kept by the caller for the next candidates; without it one is built for
/// this call.
LoopVerification VerifyLoop(const Place& query, const Place& place,
                            const FaceConfiguration& configuration,
                            const LoopVerificationOptions& options = {},
                            const DescriptorIndex* place_index = nullptr);

/// The descriptor index VerifyLoop matches a query against: the place's keypoints with depth,
/// 32 Best-Bin-First checks a query (as the odometry's registration).
DescriptorIndex PlaceKeypointIndex(const Place& place);

}  // namespace cairn
