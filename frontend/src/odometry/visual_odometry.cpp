#include "cairn/frontend/visual_odometry.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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

OdometryOptions OdometryOptions::ForMode(OdometryMode mode) {
  OdometryOptions options;
  options.mode = mode;
  if (mode == OdometryMode::kOrb) {
    options.features.detection_scale = 0.5;
    options.icp.translation_tolerance_m = 3e-4;
    options.icp.rotation_tolerance_rad = 3e-4;
  }
  return options;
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

// What the pipeline extracts from one frame. Owned through a shared pointer: the same data is the
// previous frame, the keyframe and the last frame at once, never copied. Everything past the
// intensity keypoints is computed when first needed (VisualOdometry::Impl's accessors).
struct FrameData {
  Frame frame;    // the input, shallow (images, depth, camera, truth): for the lazy stages
  cv::Mat valid;  // frame.ValidMask()
  bool has_truth = false;  // object ids and true poses, and the recall is evaluated
  Pose3 T_world_camera;
  // Once the frame is a keyframe, its features, depth features and clusters have moved into
  // keyframes[record] (read them through Impl::Features and friends, never directly).
  int record = -1;
  FeatureSet features;
  cv::Mat foreground;      // DepthForegroundMask, once it is needed (Impl::Foreground)
  bool clustered = false;  // depth_features, clusters and clustering are computed
  FeatureSet depth_features;
  std::vector<LandmarkCluster> clusters;
  ClusteringReport clustering;
  // ICP: the frame's sampled cloud as a source (every frame), then, once it is a reference, the
  // prepared target built from it (kd-tree and normals, reused by every frame registered to it).
  std::optional<std::vector<Eigen::Vector3d>> cloud, landmark_cloud;
  std::optional<PointToPlaneTarget> target, landmark_target;
  // As a reference: the descriptor index over its keypoints with depth, built once.
  std::optional<DescriptorIndex> keypoint_index;
  // dSig: the features, and as a reference their kd-tree and the ICP target of their cloud.
  std::optional<DsigFeatures> dsig;
  std::optional<DsigIndex> dsig_index;
  std::optional<PointToPlaneTarget> dsig_target;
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
  // What the matching computed, for the recall evaluation and the frame detail (not recomputed).
  std::optional<ClusterMatchResult> cluster_matches;     // when both frames had clusters
  // The appearance-only association, when the guided pass replaced it in cluster_matches.
  std::optional<ClusterMatchResult> appearance_cluster_matches;
  std::optional<std::vector<KeypointMatch>> single_matches;  // keypoints with depth on both sides
  // RANSAC's inliers as indices into cluster_matches->AllMatches(), when it ran on those matches.
  std::optional<std::vector<int>> cluster_inliers;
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
  using FramePtr = std::shared_ptr<FrameData>;

  OdometryOptions options;
  FeatureDetector detector;
  FeatureDetector depth_detector;  // on the depth grey image: low contrast, no cap (little texture)
  std::vector<OdometryKeyframe> keyframes;
  FramePtr keyframe;  // the last keyframe's data
  FramePtr previous;  // the previous frame's data
  std::optional<Pose3> T_previous_current_velocity;  // last inter-frame motion, for the fallback
  int frames = 0;
  int frames_since_keyframe = 0;

  // The last frame and how it matched its keyframe; LastFrameDetail() assembles the detail from
  // them on request (copies only then).
  struct LastFrame {
    FramePtr frame;
    FramePtr reference;  // the keyframe matched against
    int reference_keyframe = -1;
    std::optional<ClusterMatchResult> cluster_matches;
    std::optional<std::vector<int>> cluster_inliers;
    std::optional<Pose3> T_reference_current;  // when the registration to the keyframe succeeded
  } last;
  mutable std::optional<OdometryFrameDetail> detail;

  explicit Impl(const OdometryOptions& o)
      : options(o), detector(DetectorOptions(o)), depth_detector(DepthDetectorOptions(o)) {}

  static FeatureOptions DepthDetectorOptions(const OdometryOptions& o) {
    FeatureOptions f = DetectorOptions(o);
    f.sift_contrast_threshold = o.depth_sift_contrast_threshold;
    f.max_features = 0;
    f.detection_scale = 1.0;  // the depth silhouettes are thin: full resolution
    return f;
  }

  static FeatureOptions DetectorOptions(const OdometryOptions& o) {
    FeatureOptions f = o.features;
    f.detector = o.mode == OdometryMode::kOrb ? DetectorKind::kOrb : DetectorKind::kSift;
    return f;
  }

  // ---- the frame's data, through its keyframe record once it is a keyframe -------------------

  const FeatureSet& Features(const FrameData& d) const {
    return d.record >= 0 ? keyframes[static_cast<std::size_t>(d.record)].features : d.features;
  }
  const FeatureSet& DepthFeatures(const FrameData& d) const {
    return d.record >= 0 ? keyframes[static_cast<std::size_t>(d.record)].depth_features : d.depth_features;
  }
  const std::vector<LandmarkCluster>& Clusters(const FrameData& d) const {
    return d.record >= 0 ? keyframes[static_cast<std::size_t>(d.record)].clusters : d.clusters;
  }

  bool NeedsClustersEveryFrame() const {
    return options.use_clusters && (options.clusters_every_frame || options.register_with_clusters);
  }

  // The frame's depth foreground (background subtraction, seed 000 Sect. 3.2.1 step 1), computed
  // once for the priority keypoints, the depth keypoints and the clusters.
  const cv::Mat& Foreground(FrameData& d) const {
    if (d.foreground.empty()) d.foreground = DepthForegroundMask(d.frame, options.clusters);
    return d.foreground;
  }

  // Depth keypoints and landmark clusters (seed 000 Sect. 3.2), once per frame when first needed:
  // keyframes, cluster registration, recall evaluation, the frame detail.
  void Cluster(FrameData& d, OdometryStageTimes* times) const {
    if (d.clustered || !options.use_clusters || options.mode == OdometryMode::kDsig) return;
    auto start = Clock::now();
    // The seed's depth keypoints: on the foreground's depth grey image (background subtracted).
    const cv::Mat depth_grey = ForegroundDepthGrey(d.frame, Foreground(d));
    d.depth_features = depth_detector.Detect(depth_grey, cv::Mat(), d.frame.depth, d.valid, d.frame.camera);
    times->detect_depth += MillisecondsSince(start);
    start = Clock::now();
    d.clusters = ClusterLandmarks(d.frame, d.depth_features, d.features, options.clusters, &d.clustering,
                                  Foreground(d));
    times->cluster += MillisecondsSince(start);
    d.clustered = true;
  }

  // The ICP cloud of a frame (every icp_pixel_stride-th valid pixel, or only those inside the
  // landmark clusters), sampled once.
  const std::vector<Eigen::Vector3d>& Cloud(FrameData& d, bool landmarks, OdometryStageTimes* times) const {
    std::optional<std::vector<Eigen::Vector3d>>& cloud = landmarks ? d.landmark_cloud : d.cloud;
    if (!cloud) {
      if (landmarks) Cluster(d, times);
      const auto start = Clock::now();
      cloud = internal::SampleCloud(d.frame, d.valid, options.icp_pixel_stride, landmarks ? &Clusters(d) : nullptr,
                                    options.clusters.min_depth_m, options.clusters.max_depth_m);
      times->icp += MillisecondsSince(start);
    }
    return *cloud;
  }

  // A reference frame's cloud prepared for point-to-plane ICP, built the first time a frame is
  // registered to it and reused by the later ones. A reference is never a source again: its
  // sampled cloud moves into the target.
  const PointToPlaneTarget& Target(FrameData& d, bool landmarks, OdometryStageTimes* times) const {
    std::optional<PointToPlaneTarget>& target = landmarks ? d.landmark_target : d.target;
    if (!target) {
      Cloud(d, landmarks, times);
      const auto start = Clock::now();
      std::optional<std::vector<Eigen::Vector3d>>& cloud = landmarks ? d.landmark_cloud : d.cloud;
      target.emplace(std::move(*cloud), options.icp.normal_neighbours, options.icp.boundary_ratio);
      cloud.reset();
      times->icp += MillisecondsSince(start);
    }
    return *target;
  }

  std::size_t LandmarkPoints(FrameData& d, OdometryStageTimes* times) const {
    return d.landmark_target ? d.landmark_target->size() : Cloud(d, true, times).size();
  }

  FrameData Extract(const Frame& frame, OdometryStageTimes* times) const {
    FrameData data;
    // What the later stages read (headers only; the sensor's raw fringe and amplitude images are
    // not kept alive).
    data.frame.timestamp = frame.timestamp;
    data.frame.image = frame.image;
    data.frame.depth = frame.depth;
    data.frame.valid = frame.valid;
    data.frame.camera = frame.camera;
    data.frame.T_world_camera_truth = frame.T_world_camera_truth;
    data.frame.depth_truth = frame.depth_truth;
    data.frame.object_ids = frame.object_ids;
    data.frame.face_ids = frame.face_ids;
    data.frame.source = frame.source;
    data.valid = frame.ValidMask();
    data.has_truth = options.evaluate_recall && options.mode != OdometryMode::kDsig && HasRecallTruth(frame);
    if (options.mode == OdometryMode::kDsig) return data;
    const auto start = Clock::now();
    // The extra keypoint budget goes to the depth foreground, where the landmark clusters form.
    const bool prioritised = options.use_clusters && options.features.priority_features > 0 &&
                             options.features.max_features > 0 && detector.options().detector != DetectorKind::kOrb;
    const cv::Mat priority = prioritised ? Foreground(data) : cv::Mat();
    data.features = detector.Detect(IntensityImage(frame), cv::Mat(), frame.depth, data.valid, frame.camera,
                                    priority);
    times->detect_intensity = MillisecondsSince(start);
    if (!options.use_clusters) {
      for (const Keypoint& k : data.features.keypoints)
        (k.has_depth ? data.clustering.keypoints_kept : data.clustering.keypoints_dropped)++;
    } else if (NeedsClustersEveryFrame() || data.has_truth) {
      Cluster(data, times);
    }
    return data;
  }

  // The keypoints matched one by one for the registration: with depth, and not one of the
  // foreground's extra keypoints (Keypoint::priority), which are there for the clusters: the
  // registration sees the strongest keypoints wherever they are (the floor's too).
  // with_depth: only those with depth (the registration's); false: with or without (the
  // single-keypoint baseline of the recall evaluation).
  static std::vector<int> RegistrationKeypoints(const FeatureSet& f, bool with_depth) {
    std::vector<int> subset;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (!f.keypoints[i].priority && (f.keypoints[i].has_depth || !with_depth)) subset.push_back(static_cast<int>(i));
    return subset;
  }

  // Keypoint matches (index into current, index into reference) with depth on both sides. The
  // clusters are matched when both frames have them (for the registration, the statistics and the
  // recall); the registration uses every keypoint with depth unless register_with_clusters.
  std::vector<KeypointMatch> Match(const FrameData& current, FrameData& reference,
                                   RegistrationResult* result) const {
    std::vector<KeypointMatch> matches;
    const FeatureSet& features_current = Features(current);
    const FeatureSet& features_reference = Features(reference);
    if (options.use_clusters && current.clustered && reference.clustered) {
      result->cluster_matches = MatchClusters(features_current, Clusters(current), features_reference,
                                              Clusters(reference), options.matching);
      result->matched_clusters = static_cast<int>(result->cluster_matches->clusters.size());
      if (options.register_with_clusters) matches = result->cluster_matches->AllMatches();
    }
    const bool with_clusters = options.use_clusters && options.register_with_clusters;
    if (!with_clusters ||
        (options.single_keypoint_fallback && static_cast<int>(matches.size()) < options.min_inliers)) {
      result->single_keypoints = with_clusters;
      const std::vector<int> with_depth_current = RegistrationKeypoints(features_current, true);
      if (!reference.keypoint_index)  // once per reference: every frame registered to it reuses it
        reference.keypoint_index.emplace(features_reference, RegistrationKeypoints(features_reference, true),
                                         options.registration_flann_checks);
      matches = reference.keypoint_index->Match(features_current, with_depth_current, options.matching.ratio);
      result->single_matches = matches;
    }
    return matches;
  }

  RegistrationResult Register(FrameData& current, FrameData& reference, OdometryStageTimes* times) const {
    if (options.mode == OdometryMode::kDsig) return RegisterDsig(current, reference, times);
    RegistrationResult keypoints = RegisterKeypoints(current, reference, times);
    if (keypoints.ok || !options.dsig_fallback) return keypoints;
    RegistrationResult dsig = RegisterDsig(current, reference, times);
    if (!dsig.ok) {
      keypoints.failure += "; dSig: " + dsig.failure;
      return keypoints;
    }
    dsig.failure = keypoints.failure;  // why the keypoints were not enough
    // The keypoint matching stays available to the recall evaluation and the frame detail.
    dsig.matched_clusters = keypoints.matched_clusters;
    dsig.cluster_matches = std::move(keypoints.cluster_matches);
    dsig.single_matches = std::move(keypoints.single_matches);
    return dsig;
  }

  const DsigFeatures& Dsig(FrameData& data, OdometryStageTimes* times) const {
    if (!data.dsig) {
      const auto start = Clock::now();
      data.dsig = ComputeDsig(data.frame.depth, data.valid, data.frame.camera, options.dsig);
      times->detect_depth += MillisecondsSince(start);
    }
    return *data.dsig;
  }

  RegistrationResult RegisterDsig(FrameData& current, FrameData& reference, OdometryStageTimes* times) const {
    RegistrationResult result;
    result.used_dsig = true;
    const DsigFeatures& a = Dsig(current, times);
    const DsigFeatures& b = Dsig(reference, times);
    auto start = Clock::now();
    if (!reference.dsig_index) reference.dsig_index.emplace(b);  // once per reference
    const std::vector<KeypointMatch> matches = MatchDsig(a, *reference.dsig_index, options.dsig);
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
    if (!reference.dsig_target)
      reference.dsig_target.emplace(b.cloud, options.dsig_icp.normal_neighbours,
                                    options.dsig_icp.boundary_ratio);
    const IcpResult icp = AlignPointToPlane(a.cloud, *reference.dsig_target, ransac.T_a_b, options.dsig_icp);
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

  RegistrationResult RegisterKeypoints(FrameData& current, FrameData& reference, OdometryStageTimes* times) const {
    RegistrationResult result;
    auto start = Clock::now();
    const std::vector<KeypointMatch> matches = Match(current, reference, &result);
    result.keypoint_matches = static_cast<int>(matches.size());
    times->match += MillisecondsSince(start);
    if (result.keypoint_matches < options.min_inliers) {
      result.failure = std::to_string(result.keypoint_matches) + " keypoint matches, need " +
                       std::to_string(options.min_inliers);
      return result;
    }
    start = Clock::now();
    const FeatureSet& features_current = Features(current);
    const FeatureSet& features_reference = Features(reference);
    std::vector<Eigen::Vector3d> points_reference, points_current;
    for (const KeypointMatch& m : matches) {
      points_current.push_back(features_current.keypoints[static_cast<std::size_t>(m.a)].point_camera);
      points_reference.push_back(features_reference.keypoints[static_cast<std::size_t>(m.b)].point_camera);
    }
    const RigidRansacResult ransac =
        EstimateRigidTransformRansac(points_reference, points_current, options.ransac);
    times->ransac += MillisecondsSince(start);
    result.inliers = static_cast<int>(ransac.inliers.size());
    if (result.cluster_matches && !result.single_matches) result.cluster_inliers = ransac.inliers;
    if (!ransac.ok || result.inliers < options.min_inliers) {
      result.failure = ransac.ok ? std::to_string(result.inliers) + " RANSAC inliers, need " +
                                       std::to_string(options.min_inliers)
                                 : "RANSAC: " + ransac.failure;
      return result;
    }
    result.ok = true;
    result.T_reference_current = ransac.T_a_b;
    std::vector<Eigen::Vector3d> inlier_points;
    for (int i : ransac.inliers) inlier_points.push_back(points_current[static_cast<std::size_t>(i)]);
    result.information = internal::PointPairInformation(
        inlier_points, std::max(ransac.inlier_rmse_m, options.icp.min_sigma_m));

    if (!options.refine_with_icp) return result;
    // ICP on the landmark points (seed 000 Eq. 8) when both frames have enough of them, from the
    // RANSAC pose (the constant-velocity guess is only the fallback's).
    const std::size_t min_points = static_cast<std::size_t>(options.min_landmark_icp_points);
    const bool landmarks = options.use_clusters && options.register_with_clusters &&
                           options.icp_on_landmarks_only && LandmarkPoints(current, times) >= min_points &&
                           LandmarkPoints(reference, times) >= min_points;
    const std::vector<Eigen::Vector3d>& source = Cloud(current, landmarks, times);
    const PointToPlaneTarget& target = Target(reference, landmarks, times);
    start = Clock::now();
    const IcpResult icp = AlignPointToPlane(source, target, result.T_reference_current, options.icp);
    times->icp += MillisecondsSince(start);
    if (!icp.converged) return result;  // keep the RANSAC estimate and its information
    // ICP must stay near the keypoint solution: a jump means it locked onto a wrong surface.
    const Pose3 change = result.T_reference_current.inverse() * icp.T_target_source;
    if (change.translation.norm() > 3.0 * options.ransac.inlier_threshold_m || change.angle() > 0.05) {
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
    const FramePtr current = std::make_shared<FrameData>(Extract(frame, &out.times));
    last = LastFrame{};
    last.frame = current;
    detail.reset();

    if (!keyframe) {
      current->T_world_camera = Pose3::Identity();
      out.registration = Registration::kFirst;
      MakeKeyframe(current, std::nullopt, Eigen::Matrix<double, 6, 6>::Zero(), false, &out);
      Finish(current, &out, start);
      return out;
    }

    const Pose3 velocity = T_previous_current_velocity.value_or(Pose3::Identity());
    const Pose3 T_world_guess = previous->T_world_camera * velocity;
    const Pose3 T_keyframe_guess = keyframe->T_world_camera.inverse() * T_world_guess;
    RegistrationResult to_keyframe = Register(*current, *keyframe, &out.times);
    out.appearance_matched_clusters = to_keyframe.matched_clusters;
    AssociateClustersWithMotion(*current, *keyframe, &to_keyframe, &out.times);
    out.matched_clusters = to_keyframe.matched_clusters;
    out.keypoint_matches = to_keyframe.keypoint_matches;
    out.inliers = to_keyframe.inliers;
    EvaluateRecall(*current, *keyframe, to_keyframe, &out);
    last.reference = keyframe;
    last.reference_keyframe = keyframes.back().id;
    last.cluster_matches = std::move(to_keyframe.cluster_matches);
    last.cluster_inliers = std::move(to_keyframe.cluster_inliers);
    if (to_keyframe.ok) last.T_reference_current = to_keyframe.T_reference_current;

    if (to_keyframe.ok) {
      out.registration = Registration::kKeyframe;
      out.used_dsig = to_keyframe.used_dsig;
      out.single_keypoints = to_keyframe.single_keypoints;
      if (to_keyframe.used_dsig && options.mode != OdometryMode::kDsig)
        out.fallback_reason = "keypoints: " + to_keyframe.failure + "; registered by dSig";
      out.degenerate = to_keyframe.degenerate;
      current->T_world_camera = keyframe->T_world_camera * to_keyframe.T_reference_current;
      if (to_keyframe.inliers < options.keyframe_min_matches)
        MakeKeyframe(current, to_keyframe.T_reference_current, to_keyframe.information, false, &out);
      else
        out.keyframe_id = keyframes.back().id;
      Finish(current, &out, start);
      return out;
    }

    // Matching against the keyframe failed: register to the previous frame; the frame becomes a
    // keyframe, its constraint is the chain keyframe -> previous -> current.
    const Pose3 T_keyframe_previous = keyframe->T_world_camera.inverse() * previous->T_world_camera;
    RegistrationResult to_previous;
    if (frames_since_keyframe > 0) to_previous = Register(*current, *previous, &out.times);
    if (to_previous.ok) {
      out.registration = Registration::kPreviousFrame;
      out.used_dsig = to_previous.used_dsig;
      out.fallback_reason = "keyframe: " + to_keyframe.failure;
      out.degenerate = to_previous.degenerate;
      current->T_world_camera = previous->T_world_camera * to_previous.T_reference_current;
      // Information of the chain: the weaker link dominates (a conservative approximation).
      MakeKeyframe(current, T_keyframe_previous * to_previous.T_reference_current,
                   to_previous.information * 0.5, false, &out);
    } else {
      out.registration = Registration::kConstantVelocity;
      out.fallback_reason = "keyframe: " + to_keyframe.failure +
                            (frames_since_keyframe > 0 ? "; previous frame: " + to_previous.failure : "");
      current->T_world_camera = T_world_guess;
      const Eigen::Matrix<double, 6, 6> weak =
          Eigen::Matrix<double, 6, 6>::Identity() * options.fallback_information;
      MakeKeyframe(current, T_keyframe_guess, weak, true, &out);
    }
    Finish(current, &out, start);
    return out;
  }

  // The guided second pass of the cluster matching with the registered motion; its association
  // replaces the appearance-only one (kept for the recall), RANSAC's inlier indices no longer apply.
  void AssociateClustersWithMotion(const FrameData& current, const FrameData& reference,
                                   RegistrationResult* registration, OdometryStageTimes* times) const {
    if (!options.guided_cluster_matching || !registration->ok || !registration->cluster_matches) return;
    const auto start = Clock::now();
    ClusterMatchResult guided = MatchClustersWithMotion(
        Features(current), Clusters(current), Features(reference), Clusters(reference),
        registration->T_reference_current, reference.frame.camera, *registration->cluster_matches,
        options.guided_matching);
    registration->appearance_cluster_matches = std::move(registration->cluster_matches);
    registration->matched_clusters = static_cast<int>(guided.clusters.size());
    registration->cluster_matches = std::move(guided);
    registration->cluster_inliers.reset();
    times->match += MillisecondsSince(start);
  }

  // Recall against the keyframe from the matches the registration made (nothing is matched twice;
  // the single keypoints only when the registration did not match them).
  void EvaluateRecall(const FrameData& current, const FrameData& reference, const RegistrationResult& registration,
                      OdometryFrameResult* out) const {
    if (!current.has_truth || !reference.has_truth) return;
    const auto start = Clock::now();
    const FeatureSet& features_current = Features(current);
    const FeatureSet& features_reference = Features(reference);
    if (registration.cluster_matches)
      out->cluster_recall = EvaluateClusterRecall(current.frame, features_current, Clusters(current),
                                                  reference.frame, features_reference, Clusters(reference),
                                                  *registration.cluster_matches);
    if (registration.appearance_cluster_matches)
      out->appearance_cluster_recall = EvaluateClusterRecall(
          current.frame, features_current, Clusters(current), reference.frame, features_reference,
          Clusters(reference), *registration.appearance_cluster_matches);
    // The single-keypoint baseline: the detector's budget, as the registration matches it (the
    // foreground's extra keypoints are for the clusters).
    const std::vector<int> baseline_current = RegistrationKeypoints(features_current, false);
    std::vector<KeypointMatch> single;
    if (!registration.single_matches)
      single = MatchKeypoints(features_current, baseline_current, features_reference,
                              RegistrationKeypoints(features_reference, false), options.matching.ratio,
                              options.matching.flann_checks);
    out->keypoint_recall = EvaluateKeypointRecall(
        current.frame, features_current, reference.frame, features_reference,
        registration.single_matches ? *registration.single_matches : single, baseline_current);
    out->times.evaluation += MillisecondsSince(start);
  }

  void MakeKeyframe(const FramePtr& current, const std::optional<Pose3>& T_keyframe_current,
                    const Eigen::Matrix<double, 6, 6>& information, bool fallback, OdometryFrameResult* out) {
    Cluster(*current, &out->times);  // keyframes carry their landmarks
    OdometryKeyframe kf;
    kf.id = keyframes.empty() ? 0 : keyframes.back().id + 1;
    kf.timestamp = current->frame.timestamp;
    kf.T_world_camera = current->T_world_camera;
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
    // The keypoints and clusters move into the record; the frame reads them from there.
    kf.features = std::move(current->features);
    kf.depth_features = std::move(current->depth_features);
    kf.clusters = std::move(current->clusters);
    current->record = static_cast<int>(keyframes.size());
    keyframes.push_back(std::move(kf));
    out->is_keyframe = true;
    out->keyframe_id = keyframes.back().id;
    keyframe = current;
    frames_since_keyframe = -1;  // Finish() counts this frame
  }

  void Finish(const FramePtr& current, OdometryFrameResult* out, Clock::time_point start) {
    if (previous) T_previous_current_velocity = previous->T_world_camera.inverse() * current->T_world_camera;
    out->T_world_camera = current->T_world_camera;
    out->clustering = current->clustering;
    out->clusters = LandmarkCount(Clusters(*current));
    previous = current;
    ++frames_since_keyframe;
    ++frames;
    out->times.total = MillisecondsSince(start) - out->times.evaluation;
  }

  // The last frame's detail: its clusters (extracted now if the frame had none), and its cluster
  // matches to the keyframe with those consistent with the registered pose.
  const OdometryFrameDetail& Detail() const {
    if (detail) return *detail;
    detail.emplace();
    if (!last.frame) return *detail;
    FrameData& frame = *last.frame;
    OdometryStageTimes unused;
    Cluster(frame, &unused);
    detail->features = Features(frame);
    detail->depth_features = DepthFeatures(frame);
    detail->clusters = Clusters(frame);
    detail->clustering = frame.clustering;
    detail->reference_keyframe = last.reference_keyframe;
    if (!last.reference) return *detail;
    const FeatureSet& reference_features = Features(*last.reference);
    if (last.cluster_matches) {
      detail->cluster_matches = *last.cluster_matches;
    } else if (frame.clustered && last.reference->clustered) {
      detail->cluster_matches = MatchClusters(detail->features, detail->clusters, reference_features,
                                              Clusters(*last.reference), options.matching);
      if (options.guided_cluster_matching && last.T_reference_current)
        detail->cluster_matches = MatchClustersWithMotion(
            detail->features, detail->clusters, reference_features, Clusters(*last.reference),
            *last.T_reference_current, last.reference->frame.camera, detail->cluster_matches,
            options.guided_matching);
    }
    if (last.cluster_inliers) {
      detail->inlier_matches = *last.cluster_inliers;
    } else if (last.T_reference_current) {
      const std::vector<KeypointMatch> matches = detail->cluster_matches.AllMatches();
      for (std::size_t i = 0; i < matches.size(); ++i) {
        const Keypoint& a = detail->features.keypoints[static_cast<std::size_t>(matches[i].a)];
        const Keypoint& b = reference_features.keypoints[static_cast<std::size_t>(matches[i].b)];
        if (a.has_depth && b.has_depth &&
            (*last.T_reference_current * a.point_camera - b.point_camera).norm() <=
                options.ransac.inlier_threshold_m)
          detail->inlier_matches.push_back(static_cast<int>(i));
      }
    }
    return *detail;
  }
};

VisualOdometry::VisualOdometry(const OdometryOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}
VisualOdometry::~VisualOdometry() = default;

OdometryFrameResult VisualOdometry::Process(const Frame& frame) { return impl_->Process(frame); }
const std::vector<OdometryKeyframe>& VisualOdometry::Keyframes() const { return impl_->keyframes; }
const OdometryOptions& VisualOdometry::options() const { return impl_->options; }
const OdometryFrameDetail& VisualOdometry::LastFrameDetail() const { return impl_->Detail(); }

}  // namespace cairn
