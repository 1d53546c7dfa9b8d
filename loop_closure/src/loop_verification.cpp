#include "cairn/loop_closure/loop_verification.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "stopwatch.h"

namespace cairn {

namespace {
constexpr double kPi = 3.14159265358979323846;

using internal::MsSince;

std::vector<int> WithDepth(const FeatureSet& features) {
  std::vector<int> subset;
  for (std::size_t i = 0; i < features.keypoints.size(); ++i)
    if (features.keypoints[i].has_depth) subset.push_back(static_cast<int>(i));
  return subset;
}
}  // namespace

IcpOptions VerificationIcpOptions() {
  IcpOptions o;
  o.max_correspondence_distance_m = 0.05;
  o.huber_k = 1.5;
  o.depth_noise_weighting = true;
  return o;
}

DescriptorIndex PlaceKeypointIndex(const Place& place) {
  return DescriptorIndex(place.features, WithDepth(place.features), 32);
}

LoopVerification VerifyLoop(const Place& query, const Place& place,
                            const FaceConfiguration& configuration,
                            const LoopVerificationOptions& options,
                            const DescriptorIndex* place_index) {
  LoopVerification out;
  auto reject = [&](const std::string& why, const std::string& detail = "") {
    out.rejection = why;
    out.detail = detail;
    return out;
  };
  if (query.features.empty() || place.features.empty() ||
      query.features.descriptors.type() != place.features.descriptors.type())
    return reject("no comparable keypoints");
  auto t0 = std::chrono::steady_clock::now();
  std::optional<DescriptorIndex> own_index;
  if (!place_index) place_index = &own_index.emplace(PlaceKeypointIndex(place));
  const std::vector<KeypointMatch> matches =
      place_index->Match(query.features, WithDepth(query.features), options.ratio);
  std::vector<Eigen::Vector3d> points_place, points_query;
  const bool gate = configuration.T_place_query && !configuration.single_face;
  for (const KeypointMatch& m : matches) {
    const Eigen::Vector3d& q = query.features.keypoints[static_cast<std::size_t>(m.a)].point_camera;
    const Eigen::Vector3d& p = place.features.keypoints[static_cast<std::size_t>(m.b)].point_camera;
    if (gate && (*configuration.T_place_query * q - p).norm() > options.face_gate_m) continue;
    points_query.push_back(q);
    points_place.push_back(p);
  }
  out.keypoint_matches = static_cast<int>(points_query.size());
  out.match_ms = MsSince(t0);
  if (out.keypoint_matches < options.min_inliers)
    return reject("too few keypoint matches", std::to_string(out.keypoint_matches) + " of " +
                                                  std::to_string(options.min_inliers));
  RigidRansacOptions ransac = options.ransac;
  ransac.min_inliers = std::max(ransac.min_inliers, options.min_inliers);
  t0 = std::chrono::steady_clock::now();
  const RigidRansacResult model = EstimateRigidTransformRansac(points_place, points_query, ransac);
  out.ransac_ms = MsSince(t0);
  if (!model.converged()) return reject("ransac failed", model.message);
  out.inliers = static_cast<int>(model.inliers.size());
  out.score = out.inliers;

  for (const FaceCorrespondence& c : configuration.consistent) {
    const LandmarkFace& q = query.faces[static_cast<std::size_t>(c.query_face)];
    const LandmarkFace& p = place.faces[static_cast<std::size_t>(c.place_face)];
    const Eigen::Vector3d centroid = model.T_a_b * q.centroid_camera;
    const Eigen::Vector3d normal = model.T_a_b.rotation * q.normal_camera;
    const double angle = std::acos(std::clamp(normal.dot(p.normal_camera), -1.0, 1.0)) * 180 / kPi;
    const bool truncated = q.border_fraction > options.truncated_border_fraction ||
                           p.border_fraction > options.truncated_border_fraction;
    const double reach = truncated ? options.truncated_face_agreement_m : options.face_agreement_m;
    if (angle <= options.face_agreement_deg &&
        std::abs(p.normal_camera.dot(centroid - p.centroid_camera)) <=
            options.face_plane_distance_m &&
        (centroid - p.centroid_camera).norm() <= reach)
      ++out.agreeing_faces;
  }
  const int needed =
      std::min<int>(options.min_agreeing_faces, static_cast<int>(configuration.consistent.size()));
  if (out.agreeing_faces < needed)
    return reject("keypoints disagree with the faces",
                  std::to_string(out.agreeing_faces) + " of " + std::to_string(needed) + " agree");

  if (query.cloud_camera.empty() || place.cloud_camera.empty()) return reject("no depth cloud");
  t0 = std::chrono::steady_clock::now();
  const PointToPlaneTarget target(place.cloud_camera, options.icp.normal_neighbours,
                                  options.icp.boundary_ratio);
  const IcpResult icp = AlignPointToPlane(query.cloud_camera, target, model.T_a_b, options.icp);
  out.icp_ms = MsSince(t0);
  if (!icp.converged()) return reject("icp failed", icp.message);
  out.icp_rmse_m = icp.rmse_m;
  out.overlap =
      static_cast<double>(icp.correspondences) / static_cast<double>(query.cloud_camera.size());
  if (icp.rmse_m > options.max_icp_rmse_m)
    return reject("icp residual too large", std::to_string(icp.rmse_m) + " m");
  if (out.overlap < options.min_overlap)
    return reject("too little overlap", std::to_string(out.overlap));

  Constraint3 c;
  c.from = place.keyframe_id;
  c.to = query.keyframe_id;
  c.T_from_to = icp.T_target_source;
  c.information = icp.information;
  c.kind = ConstraintKind::kLoop;
  c.robot = query.robot;
  out.constraint = c;
  out.accepted = true;
  return out;
}

}  // namespace cairn
