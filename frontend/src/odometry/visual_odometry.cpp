#include "cairn/frontend/visual_odometry.h"

#include <chrono>
#include <cmath>
#include <string>

#include "cairn/graph/error.h"
#include "point_cloud_sampling.h"
#include "point_pair_information.h"

namespace cairn {

const char* OdometryModeName(OdometryMode mode) {
  switch (mode) {
    case OdometryMode::kSift:
      return "sift";
    case OdometryMode::kOrb:
      return "orb";
    case OdometryMode::kDsig:
      return "dsig";
  }
  return "unknown";
}

OdometryMode ParseOdometryMode(const std::string& name) {
  for (OdometryMode m : {OdometryMode::kSift, OdometryMode::kOrb, OdometryMode::kDsig})
    if (name == OdometryModeName(m)) return m;
  throw InputError("unknown odometry mode '" + name + "' (expected sift, orb or dsig)");
}

const char* RegistrationName(Registration r) {
  switch (r) {
    case Registration::kFirst:
      return "first";
    case Registration::kKeyframe:
      return "keyframe";
    case Registration::kPreviousFrame:
      return "previous_frame";
    case Registration::kConstantVelocity:
      return "constant_velocity";
  }
  return "unknown";
}

OdometryStageTimes& OdometryStageTimes::operator+=(const OdometryStageTimes& o) {
  detect_intensity += o.detect_intensity;
  detect_depth += o.detect_depth;
  cluster += o.cluster;
  match += o.match;
  ransac += o.ransac;
  icp += o.icp;
  total += o.total;
  evaluation += o.evaluation;
  return *this;
}

namespace {

using Clock = std::chrono::steady_clock;
double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What the pipeline extracts from one frame.
struct FrameData {
  double timestamp = 0;
  Pose3 T_world_camera;
  FeatureSet features;
  FeatureSet depth_features;
  std::vector<LandmarkCluster> clusters;
  std::vector<Eigen::Vector3d> icp_cloud;            // camera frame, every valid pixel in range
  std::vector<Eigen::Vector3d> icp_cloud_landmarks;  // only inside the cluster boundaries
  ClusteringReport clustering;
  Frame truth;  // object ids, depth and true pose (shallow copies), for the recall evaluation
  cv::Mat depth, valid;                 // for dSig, computed when first needed
  PinholeCamera camera;
  mutable std::optional<DsigFeatures> dsig;
};

// A registration of the current frame to a reference frame.
struct RegistrationResult {
  bool ok = false;
  Pose3 T_reference_current;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  int matched_clusters = 0;
  int keypoint_matches = 0;
  int inliers = 0;
  bool degenerate = false;
  bool used_dsig = false;
  bool single_keypoints = false;  // the clusters gave too few matches: all keypoints were matched
  std::string failure;
};

void CheckFrame(const Frame& frame) {
  const std::string name = frame.source.empty() ? "frame" : "frame " + frame.source;
  if (frame.image.empty()) throw InputError(name + ": no image");
  if (frame.depth.empty()) throw InputError(name + ": no depth image");
  if (frame.depth.type() != CV_32FC1) throw InputError(name + ": depth must be CV_32FC1 metres");
  if (frame.image.size() != frame.depth.size())
    throw InputError(name + ": image " + std::to_string(frame.image.cols) + "x" +
                     std::to_string(frame.image.rows) + " and depth " +
                     std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows) +
                     " differ in size");
  if (!frame.valid.empty() && frame.valid.size() != frame.depth.size())
    throw InputError(name + ": the validity mask and the depth differ in size");
  std::string error;
  if (!frame.camera.IsValid(&error)) throw InputError(name + ": camera: " + error);
}

}  // namespace

struct VisualOdometry::Impl {
  OdometryOptions options;
  FeatureDetector detector;
  std::vector<OdometryKeyframe> keyframes;
  std::optional<FrameData> keyframe;  // the last keyframe's data
  std::optional<FrameData> previous;  // the previous frame's data
  std::optional<Pose3> T_previous_current_velocity;  // last inter-frame motion, for the fallback
  int frames = 0;

  FeatureDetector depth_detector;  // on the depth grey image: low contrast, no cap (little texture)

  explicit Impl(const OdometryOptions& o)
      : options(o), detector(DetectorOptions(o)), depth_detector(DepthDetectorOptions(o)) {}

  static FeatureOptions DepthDetectorOptions(const OdometryOptions& o) {
    FeatureOptions f = DetectorOptions(o);
    f.sift_contrast_threshold = o.depth_sift_contrast_threshold;
    f.max_features = 0;
    return f;
  }

  static FeatureOptions DetectorOptions(const OdometryOptions& o) {
    FeatureOptions f = o.features;
    f.detector = o.mode == OdometryMode::kOrb ? DetectorKind::kOrb : DetectorKind::kSift;
    return f;
  }

  FrameData Extract(const Frame& frame, OdometryStageTimes* times) const {
    FrameData data;
    data.timestamp = frame.timestamp;
    if (options.evaluate_recall && HasRecallTruth(frame)) {
      data.truth.object_ids = frame.object_ids;
      data.truth.depth = frame.depth;
      data.truth.depth_truth = frame.depth_truth;
      data.truth.camera = frame.camera;
      data.truth.T_world_camera_truth = frame.T_world_camera_truth;
    }
    const cv::Mat valid = frame.ValidMask();
    data.depth = frame.depth;
    data.valid = valid;
    data.camera = frame.camera;
    if (options.mode == OdometryMode::kDsig) return data;
    auto start = Clock::now();
    data.features = detector.Detect(IntensityImage(frame), cv::Mat(), frame.depth, valid, frame.camera);
    times->detect_intensity = MillisecondsSince(start);
    const DepthClusterOptions& c = options.clusters;
    if (options.use_clusters) {
      start = Clock::now();
      // The seed's depth keypoints: on the foreground's depth grey image (background subtracted).
      const cv::Mat depth_grey = ForegroundDepthGrey(frame, c);
      data.depth_features = depth_detector.Detect(depth_grey, cv::Mat(), frame.depth, valid, frame.camera);
      times->detect_depth = MillisecondsSince(start);
      start = Clock::now();
      data.clusters = ClusterLandmarks(frame, data.depth_features, data.features, c, &data.clustering);
      times->cluster = MillisecondsSince(start);
    } else {
      for (const Keypoint& k : data.features.keypoints) {
        (k.has_depth ? data.clustering.keypoints_kept : data.clustering.keypoints_dropped)++;
      }
    }
    start = Clock::now();
    const bool landmarks_only = options.use_clusters && options.icp_on_landmarks_only;
    if (landmarks_only)
      data.icp_cloud_landmarks = internal::SampleCloud(frame, valid, options.icp_pixel_stride, &data.clusters,
                                                       c.min_depth_m, c.max_depth_m);
    data.icp_cloud = internal::SampleCloud(frame, valid, options.icp_pixel_stride, nullptr,
                                           c.min_depth_m, c.max_depth_m);
    times->icp += MillisecondsSince(start);
    return data;
  }

  // Keypoint matches (index into current, index into reference) with depth on both sides.
  std::vector<KeypointMatch> Match(const FrameData& current, const FrameData& reference,
                                   int* matched_clusters, ClusterMatchResult* cluster_result,
                                   bool* single_keypoints) const {
    std::vector<KeypointMatch> matches;
    *single_keypoints = false;
    if (options.use_clusters) {
      *cluster_result = MatchClusters(current.features, current.clusters, reference.features,
                                      reference.clusters, options.matching);
      *matched_clusters = static_cast<int>(cluster_result->clusters.size());
      matches = cluster_result->AllMatches();
    }
    if (!options.use_clusters || !options.register_with_clusters ||
        (options.single_keypoint_fallback && static_cast<int>(matches.size()) < options.min_inliers)) {
      *single_keypoints = options.use_clusters && options.register_with_clusters;
      std::vector<int> with_depth_current, with_depth_reference;
      for (std::size_t i = 0; i < current.features.size(); ++i)
        if (current.features.keypoints[i].has_depth) with_depth_current.push_back(static_cast<int>(i));
      for (std::size_t i = 0; i < reference.features.size(); ++i)
        if (reference.features.keypoints[i].has_depth) with_depth_reference.push_back(static_cast<int>(i));
      if (!with_depth_current.empty() && with_depth_reference.size() >= 2)
        matches = MatchKeypoints(current.features, with_depth_current, reference.features,
                                 with_depth_reference, options.matching.ratio,
                                 options.matching.flann_checks);
    }
    return matches;
  }

  RegistrationResult Register(const FrameData& current, const FrameData& reference,
                              const Pose3& T_reference_current_guess, OdometryStageTimes* times,
                              OdometryFrameDetail* detail = nullptr) const {
    if (options.mode == OdometryMode::kDsig) return RegisterDsig(current, reference, times);
    RegistrationResult keypoints =
        RegisterKeypoints(current, reference, T_reference_current_guess, times, detail);
    if (keypoints.ok || !options.dsig_fallback) return keypoints;
    RegistrationResult dsig = RegisterDsig(current, reference, times);
    if (!dsig.ok) {
      keypoints.failure += "; dSig: " + dsig.failure;
      return keypoints;
    }
    dsig.failure = keypoints.failure;  // why the keypoints were not enough
    return dsig;
  }

  const DsigFeatures& Dsig(const FrameData& data, OdometryStageTimes* times) const {
    if (!data.dsig) {
      const auto start = Clock::now();
      data.dsig = ComputeDsig(data.depth, data.valid, data.camera, options.dsig);
      times->detect_depth += MillisecondsSince(start);
    }
    return *data.dsig;
  }

  RegistrationResult RegisterDsig(const FrameData& current, const FrameData& reference,
                                  OdometryStageTimes* times) const {
    RegistrationResult result;
    result.used_dsig = true;
    const DsigFeatures& a = Dsig(current, times);
    const DsigFeatures& b = Dsig(reference, times);
    auto start = Clock::now();
    const std::vector<KeypointMatch> matches = MatchDsig(a, b, options.dsig);
    times->match += MillisecondsSince(start);
    result.keypoint_matches = static_cast<int>(matches.size());
    if (result.keypoint_matches < options.dsig_ransac.min_inliers) {
      result.failure = std::to_string(matches.size()) + " dSig matches";
      return result;
    }
    std::vector<Eigen::Vector3d> points_reference, points_current;
    for (const KeypointMatch& m : matches) {
      points_current.push_back(a.points[static_cast<std::size_t>(m.a)]);
      points_reference.push_back(b.points[static_cast<std::size_t>(m.b)]);
    }
    start = Clock::now();
    const RigidRansacResult ransac =
        EstimateRigidTransformRansac(points_reference, points_current, options.dsig_ransac);
    times->ransac += MillisecondsSince(start);
    result.inliers = static_cast<int>(ransac.inliers.size());
    if (!ransac.ok) {
      result.failure = "dSig RANSAC: " + ransac.failure;
      return result;
    }
    start = Clock::now();
    const IcpResult icp = AlignPointToPlane(a.cloud, b.cloud, ransac.T_a_b, options.dsig_icp);
    times->icp += MillisecondsSince(start);
    if (!icp.converged) {
      result.failure = "dSig ICP: " + icp.failure;
      return result;
    }
    result.ok = true;
    result.T_reference_current = icp.T_target_source;
    result.information = icp.information;
    result.degenerate = icp.degenerate;
    return result;
  }

  RegistrationResult RegisterKeypoints(const FrameData& current, const FrameData& reference,
                              const Pose3& T_reference_current_guess, OdometryStageTimes* times,
                              OdometryFrameDetail* detail = nullptr) const {
    RegistrationResult result;
    auto start = Clock::now();
    ClusterMatchResult cluster_result;
    bool single_keypoints = false;
    const std::vector<KeypointMatch> matches =
        Match(current, reference, &result.matched_clusters, &cluster_result, &single_keypoints);
    result.single_keypoints = single_keypoints;
    if (detail != nullptr) {
      detail->cluster_matches = cluster_result;
      detail->inlier_matches.clear();
    }
    result.keypoint_matches = static_cast<int>(matches.size());
    times->match += MillisecondsSince(start);
    if (result.keypoint_matches < options.min_inliers) {
      result.failure = std::to_string(result.keypoint_matches) + " keypoint matches, need " +
                       std::to_string(options.min_inliers);
      return result;
    }
    start = Clock::now();
    std::vector<Eigen::Vector3d> points_reference, points_current;
    for (const KeypointMatch& m : matches) {
      points_current.push_back(current.features.keypoints[m.a].point_camera);
      points_reference.push_back(reference.features.keypoints[m.b].point_camera);
    }
    const RigidRansacResult ransac =
        EstimateRigidTransformRansac(points_reference, points_current, options.ransac);
    times->ransac += MillisecondsSince(start);
    result.inliers = static_cast<int>(ransac.inliers.size());
    if (detail != nullptr && options.use_clusters && !single_keypoints) detail->inlier_matches = ransac.inliers;
    if (!ransac.ok || result.inliers < options.min_inliers) {
      result.failure = ransac.ok ? std::to_string(result.inliers) + " RANSAC inliers, need " +
                                       std::to_string(options.min_inliers)
                                 : "RANSAC: " + ransac.failure;
      return result;
    }
    (void)T_reference_current_guess;
    result.ok = true;
    result.T_reference_current = ransac.T_a_b;
    std::vector<Eigen::Vector3d> inlier_points;
    for (int i : ransac.inliers) inlier_points.push_back(points_current[i]);
    result.information = internal::PointPairInformation(
        inlier_points, std::max(ransac.inlier_rmse_m, options.icp.min_sigma_m));

    if (!options.refine_with_icp) return result;
    start = Clock::now();
    // ICP on the landmark points (seed 000 Eq. 8) when both frames have enough of them.
    const std::size_t min_points = static_cast<std::size_t>(options.min_landmark_icp_points);
    const bool landmarks = options.register_with_clusters &&
                           current.icp_cloud_landmarks.size() >= min_points &&
                           reference.icp_cloud_landmarks.size() >= min_points;
    const IcpResult icp = AlignPointToPlane(landmarks ? current.icp_cloud_landmarks : current.icp_cloud,
                                            landmarks ? reference.icp_cloud_landmarks : reference.icp_cloud,
                                            result.T_reference_current, options.icp);
    times->icp += MillisecondsSince(start);
    if (!icp.converged) return result;  // keep the RANSAC estimate and its information
    // ICP must stay near the keypoint solution: a jump means it locked onto a wrong surface.
    const Pose3 change = result.T_reference_current.inverse() * icp.T_target_source;
    if (change.translation.norm() > 3.0 * options.ransac.inlier_threshold_m ||
        change.angle() > 0.05) {
      return result;
    }
    result.T_reference_current = icp.T_target_source;
    result.degenerate = icp.degenerate;
    // A degenerate ICP constrains only some directions: the keypoints constrain the rest.
    result.information = icp.degenerate ? Eigen::Matrix<double, 6, 6>(icp.information + result.information)
                                        : icp.information;
    return result;
  }

  OdometryFrameResult Process(const Frame& frame) {
    CheckFrame(frame);
    const auto start = Clock::now();
    OdometryFrameResult out;
    out.timestamp = frame.timestamp;
    FrameData current = Extract(frame, &out.times);
    last_detail = OdometryFrameDetail{};
    last_detail.features = current.features;
    last_detail.depth_features = current.depth_features;
    last_detail.clusters = current.clusters;
    out.clustering = current.clustering;
    out.clusters = static_cast<int>(current.clusters.size());

    if (!keyframe) {
      current.T_world_camera = Pose3::Identity();
      out.registration = Registration::kFirst;
      MakeKeyframe(current, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero(), false, &out);
      Finish(std::move(current), &out, start);
      return out;
    }

    const Pose3 velocity = T_previous_current_velocity.value_or(Pose3::Identity());
    const Pose3 T_world_guess = previous->T_world_camera * velocity;
    const Pose3 T_keyframe_guess = keyframe->T_world_camera.inverse() * T_world_guess;
    last_detail.reference_keyframe = keyframes.back().id;
    const RegistrationResult to_keyframe =
        Register(current, *keyframe, T_keyframe_guess, &out.times, &last_detail);
    out.matched_clusters = to_keyframe.matched_clusters;
    out.keypoint_matches = to_keyframe.keypoint_matches;
    out.inliers = to_keyframe.inliers;
    EvaluateRecall(current, *keyframe, &out);

    if (to_keyframe.ok) {
      out.registration = Registration::kKeyframe;
      out.used_dsig = to_keyframe.used_dsig;
      out.single_keypoints = to_keyframe.single_keypoints;
      if (to_keyframe.used_dsig && options.mode != OdometryMode::kDsig)
        out.fallback_reason = "keypoints: " + to_keyframe.failure + "; registered by dSig";
      out.degenerate = to_keyframe.degenerate;
      current.T_world_camera = keyframe->T_world_camera * to_keyframe.T_reference_current;
      if (to_keyframe.inliers < options.keyframe_min_matches)
        MakeKeyframe(current, to_keyframe.T_reference_current, to_keyframe.information, false, &out);
      else
        out.keyframe_id = keyframes.back().id;
      Finish(std::move(current), &out, start);
      return out;
    }

    // Matching against the keyframe failed: register to the previous frame; the frame becomes a
    // keyframe, its constraint is the chain keyframe -> previous -> current.
    const Pose3 T_keyframe_previous = keyframe->T_world_camera.inverse() * previous->T_world_camera;
    RegistrationResult to_previous;
    if (frames_since_keyframe_ > 0)
      to_previous = Register(current, *previous, velocity, &out.times);
    if (to_previous.ok) {
      out.registration = Registration::kPreviousFrame;
      out.used_dsig = to_previous.used_dsig;
      out.fallback_reason = "keyframe: " + to_keyframe.failure;
      out.degenerate = to_previous.degenerate;
      current.T_world_camera = previous->T_world_camera * to_previous.T_reference_current;
      // Information of the chain: the weaker link dominates (a conservative approximation).
      MakeKeyframe(current, T_keyframe_previous * to_previous.T_reference_current,
                   to_previous.information * 0.5, false, &out);
    } else {
      out.registration = Registration::kConstantVelocity;
      out.fallback_reason = "keyframe: " + to_keyframe.failure +
                            (frames_since_keyframe_ > 0 ? "; previous frame: " + to_previous.failure : "");
      current.T_world_camera = T_world_guess;
      const Eigen::Matrix<double, 6, 6> weak =
          Eigen::Matrix<double, 6, 6>::Identity() * options.fallback_information;
      MakeKeyframe(current, T_keyframe_guess, weak, true, &out);
    }
    Finish(std::move(current), &out, start);
    return out;
  }

  void EvaluateRecall(const FrameData& current, const FrameData& reference, OdometryFrameResult* out) const {
    if (options.mode == OdometryMode::kDsig) return;  // no keypoints to evaluate
    if (!HasRecallTruth(current.truth) || !HasRecallTruth(reference.truth)) return;
    const auto start = Clock::now();
    if (options.use_clusters) {
      const ClusterMatchResult clusters = MatchClusters(current.features, current.clusters, reference.features,
                                                        reference.clusters, options.matching);
      out->cluster_recall = EvaluateClusterRecall(current.truth, current.features, current.clusters,
                                                  reference.truth, reference.features, reference.clusters,
                                                  clusters);
    }
    const std::vector<KeypointMatch> single =
        MatchKeypoints(current.features, {}, reference.features, {}, options.matching.ratio,
                       options.matching.flann_checks);
    out->keypoint_recall = EvaluateKeypointRecall(current.truth, current.features, reference.truth,
                                                  reference.features, single);
    out->times.evaluation += MillisecondsSince(start);
  }

  void MakeKeyframe(const FrameData& current, const std::optional<Pose3>& T_keyframe_current,
                    const Eigen::Matrix<double, 6, 6>& information, bool fallback,
                    OdometryFrameResult* out) {
    OdometryKeyframe kf;
    kf.id = keyframes.empty() ? 0 : keyframes.back().id + 1;
    kf.timestamp = current.timestamp;
    kf.T_world_camera = current.T_world_camera;
    kf.features = current.features;
    kf.depth_features = current.depth_features;
    kf.clusters = current.clusters;
    if (T_keyframe_current) {
      Constraint3 c;
      c.from = keyframes.back().id;
      c.to = kf.id;
      c.T_from_to = *T_keyframe_current;
      c.information = information;
      c.kind = ConstraintKind::kOdometry;
      kf.constraint_from_previous = c;
      kf.constraint_is_fallback = fallback;
    }
    keyframes.push_back(std::move(kf));
    out->is_keyframe = true;
    out->keyframe_id = keyframes.back().id;
    keyframe = current;
    frames_since_keyframe_ = -1;  // Finish() counts this frame
  }

  void Finish(FrameData current, OdometryFrameResult* out, Clock::time_point start) {
    if (previous) T_previous_current_velocity = previous->T_world_camera.inverse() * current.T_world_camera;
    out->T_world_camera = current.T_world_camera;
    previous = std::move(current);
    ++frames_since_keyframe_;
    ++frames;
    out->times.total = MillisecondsSince(start) - out->times.evaluation;
  }

  int frames_since_keyframe_ = 0;
  OdometryFrameDetail last_detail;
};

VisualOdometry::VisualOdometry(const OdometryOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
VisualOdometry::~VisualOdometry() = default;

OdometryFrameResult VisualOdometry::Process(const Frame& frame) { return impl_->Process(frame); }
const std::vector<OdometryKeyframe>& VisualOdometry::Keyframes() const { return impl_->keyframes; }
const OdometryOptions& VisualOdometry::options() const { return impl_->options; }
const OdometryFrameDetail& VisualOdometry::LastFrameDetail() const { return impl_->last_detail; }

}  // namespace cairn
