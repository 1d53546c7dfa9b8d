#pragma once
// The frontend pipeline (seed 000 Sect. 3.2-3.3 and Fig. 3, seed 001 Sect. III keyframing), as
// explicit steps over one frame's value (processed_frame.h): keypoints on the intensity image ->
// depth keypoints and landmark clusters -> registration to the last keyframe (keypoint matches,
// three-point RANSAC, point-to-plane ICP; registration.h) -> the keyframe rule (keyframe_rule.h)
// -> pose and constraint. Keyframes go to a bounded store (odometry_keyframe.h); recall
// evaluation and drawing detail are observers (odometry_observer.h), none unless attached.
//
// Keyframes: every frame is matched against the last keyframe. When the matches fall below
// `keyframe_min_matches`, the frame becomes a keyframe. When matching against the keyframe fails,
// the frame is registered to the previous frame and becomes a keyframe. When that fails too (dark,
// depth-less or featureless frames), the pose is the constant-velocity guess with a weak
// information, and the constraint is marked as a fallback.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/covisibility.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/dsig.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/frame.h"
#include "cairn/frontend/icp.h"
#include "cairn/frontend/odometry_keyframe.h"
#include "cairn/frontend/odometry_observer.h"
#include "cairn/frontend/reprojection_refinement.h"
#include "cairn/frontend/rigid_ransac.h"
#include "cairn/graph/pose.h"

namespace cairn {

// kSift: SIFT keypoints (the seed); kOrb: the fast mode; kDsig: range only (seed 001), for dark
// and textureless scenes. SIFT and ORB fall back to dSig when keypoint registration fails.
enum class OdometryMode { kSift, kOrb, kDsig };
const char* ToString(OdometryMode mode);  // "sift", "orb", "dsig"
std::optional<OdometryMode> OdometryModeFromString(const std::string& text);  // nullopt: unknown

struct OdometryOptions {
  OdometryMode mode = OdometryMode::kSift;
  // The intensity keypoints; the detector follows `mode` (sift / orb). features.detection_scale
  // stays 1 (full size): half size is faster but drifts more on the synthetic loop. The depth
  // keypoints are always detected at full size (thin silhouettes). features.priority_features: up
  // to 1500 keypoints more on the depth foreground, for the clusters, the strongest there among
  // the 3000 strongest detections (priority_candidates), beyond the 1500 strongest the
  // registration matches (the floor and the checkerboards take most of those and leave some
  // objects a few keypoints). The registration keeps its keypoints: with the budget given to the
  // foreground first, the floor loses its keypoints and the registration falls back. The fast
  // (orb) mode has no priority keypoints. docs/benchmark_notes.md (2026-12-13/14) has the
  // measurements behind these choices.
  FeatureOptions features = [] {
    FeatureOptions f;
    f.priority_features = 1500;
    f.priority_candidates = 3000;
    return f;
  }();
  bool depth_keypoints = true;  // SIFT on the depth grey image for the clusters (seed 000)
  double depth_sift_contrast_threshold = 0.005;  // depth grey images have little texture
  bool use_clusters = true;                      // extract landmark clusters (keyframes carry them)
  // The clusters (and the depth keypoints they come from) are extracted where they are used:
  // keyframes, every frame when register_with_clusters, and frames an observer wants them on
  // (OdometryObserver::WantsClusters). true: on every frame (for the per-frame cluster statistics
  // of OdometryFrameResult; the registration does not change).
  bool clusters_every_frame = false;
  // Register with the cluster matches only (seed 000: keypoints outside clusters are dropped).
  // Off by default: on the synthetic rubble and on fr1/xyz, matching every keypoint with depth
  // (single-keypoint matching) gives less drift (docs/benchmarks.md); the clusters are still
  // extracted, matched for the recall figures, and kept with the keyframes as landmarks.
  // When the clusters give too few matches (few or no clusters: flat or cluttered real scenes),
  // match every keypoint with depth before falling back to dSig.
  bool single_keypoint_fallback = true;
  bool register_with_clusters = false;
  DepthClusterOptions clusters;
  ClusterMatchOptions matching;
  // Once the frame is registered to its keyframe, the clusters are associated again with the
  // registered motion (MatchClustersWithMotion: each keypoint sought only near where it must
  // appear); the result replaces the appearance-only association (OdometryFrameResult keeps the
  // recall of both). The registration itself does not change.
  bool guided_cluster_matching = true;
  GuidedClusterMatchOptions guided_matching;
  RigidRansacOptions ransac;
  // ICP refinement: the reference's whole sampled cloud is the target (prepared once per keyframe),
  // at most max_source_points of the frame's are the source (a 640x480 frame sampled every 4th
  // pixel has ~19000; ICP's cost is about linear in the source points).
  // Three settings against the systematic errors of a keyframe step (docs/benchmark_notes.md,
  // 2026-12-13, has the measurements that chose them and the source-point count):
  //  - boundary_ratio: the clouds are sampled on the pixel grid, so the reference's boundary
  //    points (image border, depth shadows) are recognised and left out; with them, the source
  //    points outside the reference's view are pulled to its border, a one-sided force that biases
  //    the rotation in proportion to the non-overlapping part;
  //  - huber_k: depth outliers within d_max (mixed pixels, mis-decoded fringes of the structured
  //    light) do not weigh quadratically;
  //  - depth_noise_weighting: the depth noise of these sensors grows as z^2, so far points weigh
  //    less.
  IcpOptions icp = [] {
    IcpOptions o;
    o.max_source_points = 9000;
    o.boundary_ratio = 0.3;
    o.huber_k = 3.0;
    o.depth_noise_weighting = true;
    return o;
  }();
  bool refine_with_icp = true;
  // The keypoint registration's pose (ICP's, or RANSAC's when ICP did not refine it) refined on
  // the RANSAC inliers' reprojection errors in both images, with that pose's information as the
  // prior (reprojection_refinement.h): the pixels pin the rotation, which depth noise growing as
  // z^2 leaves loose in a 3D fit. The information handed to the keyframe graph stays the prior's.
  bool refine_with_reprojection = true;
  ReprojectionRefinementOptions reprojection;
  // When set, a depth image captured at another instant than the colour image
  // (Frame::depth_time_offset_s) is moved to the colour image's instant with the last inter-frame
  // motion as the velocity (depth_time_compensation.h), before any step reads it. Off by default:
  // docs/benchmark_notes.md (2026-12-25) has what it gave on the real sequences.
  bool compensate_depth_time = false;
  DsigOptions dsig;
  // try dSig when keypoint registration fails (sift / orb): on the keyframe after the keypoints
  // failed on both the keyframe and the previous frame, then on the previous frame
  bool dsig_fallback = true;
  RigidRansacOptions dsig_ransac = {0.05, 1000, 0.999, 8};  // grid keypoints are poorly localised
  IcpOptions dsig_icp;                                      // on the downsampled clouds
  int icp_pixel_stride = 4;            // depth pixels sampled for ICP (every n-th row and column)
  bool icp_on_landmarks_only = true;   // seed 000 Eq. 8: only points inside cluster boundaries
  int min_landmark_icp_points = 1500;  // fewer landmark points: ICP on the whole depth image
  int min_inliers = 12;                // fewer RANSAC inliers: the registration failed
  int keyframe_min_matches = 60;       // fewer inliers against the keyframe: new keyframe
  // A frame that becomes a keyframe by keyframe_min_matches (its registration to the keyframe is
  // weak) is registered to the previous frame too; when that registration has more inliers, the
  // new keyframe's pose and constraint are the chain keyframe -> previous frame -> frame, with
  // the two registrations' information composed (graph/information.h, ComposedInformation).
  bool weak_keyframe_link_via_previous = true;
  // Best-Bin-First leaves visited per query when matching every keypoint against the reference
  // for the registration (the cluster matching keeps matching.flann_checks); 32 gave the same poses
  // as 64 in less time (docs/benchmark_notes.md, 2026-12-13).
  int registration_flann_checks = 32;
  // Weak information of a constant-velocity fallback (per unit: 1/m^2, 1/rad^2).
  double fallback_information = 1.0;
  // The keyframes' memory bound (odometry_keyframe.h).
  KeyframeStoreOptions keyframe_store;
  // The covisibility window: a new keyframe is registered to the recent keyframes that see the
  // same part of the scene, not only to its predecessor (covisibility.h).
  CovisibilityOptions covisibility;

  /// The defaults of a mode (mode set, everything else as above except): kOrb, the fast mode,
  /// trades a little accuracy for time, with the intensity keypoints detected at half size
  /// (features.detection_scale 0.5) and ICP stopped at steps of 0.3 mm / 0.3 mrad (tolerances 3e-4
  /// instead of 1e-5); docs/benchmark_notes.md (2026-12-13) has what that cost and saved.
  static OdometryOptions ForMode(OdometryMode mode);

  /// The intensity keypoints' settings the odometry detects with: `features`, the detector that
  /// `mode` names (ORB for kOrb, SIFT otherwise).
  FeatureOptions IntensityFeatureOptions() const;
};

/// Time spent in each stage of one frame, milliseconds (the analogue of seed 000 Table 2).
struct OdometryStageTimes {
  double detect_intensity = 0, detect_depth = 0, cluster = 0, match = 0, ransac = 0, icp = 0,
         total = 0;
  double reprojection = 0;  // the reprojection refinement after ICP (inside `total`)
  double depth_time = 0;    // moving the depth to the colour image's instant (inside `total`)
  // A new keyframe's registrations to its covisible keyframes (inside `total`; their matching,
  // RANSAC and ICP are counted here, not in match / ransac / icp).
  double covisibility = 0;
  double evaluation = 0;  // the observers (OdometryObserver::OnFrame), outside `total`
  OdometryStageTimes& operator+=(const OdometryStageTimes& o);
};

enum class Registration { kFirst, kKeyframe, kPreviousFrame, kConstantVelocity };
const char* ToString(Registration registration);  // "first", "keyframe", ...

struct OdometryFrameResult {
  double timestamp = 0;
  Pose3 T_world_camera;
  Registration registration = Registration::kFirst;
  bool is_keyframe = false;
  int keyframe_id = 0;               // the keyframe this frame was registered to (or is)
  bool degenerate = false;           // the registration left a direction unconstrained
  std::string degenerate_direction;  // which (RegistrationResult::degenerate_direction)
  bool icp_degenerate = false;       // the depth alone left one, the keypoints constrained it
  bool used_dsig = false;            // registered by dSig (mode dsig, or the keypoints failed)
  bool single_keypoints = false;     // the clusters gave too few matches: matched every keypoint
  std::string fallback_reason;       // why the registration fell back ("" when it did not)
  // The frame's clustering (zero when it needed no clusters: see clusters_every_frame).
  ClusteringReport clustering;
  int clusters = 0;  // landmark clusters (weak ones not counted; clustering.weak_clusters has them)
  bool clustered = false;  // the cluster step ran on this frame (`clusters` counts its clusters)
  // Whether the cluster association ran (both the frame and its keyframe had clusters).
  bool clusters_matched = false;
  int matched_clusters =
      0;  // against the keyframe, when both have clusters (the frame's weak ones included)
  int appearance_matched_clusters =
      0;  // of those, before the guided pass (= matched_clusters without it)
  // Of the registration that gave the pose (registration kKeyframe or kPreviousFrame); of the
  // failed one to the keyframe for kConstantVelocity.
  int keypoint_matches = 0;
  int inliers = 0;
  bool refined_by_icp = false;           // ICP refined the registration that gave the pose
  bool refined_by_reprojection = false;  // and the keypoints' reprojection errors refined it
  // A new keyframe's covisibility registrations (zero on other frames).
  CovisibilityReport covisibility;
  OdometryStageTimes times;
};

class VisualOdometry {
 public:
  explicit VisualOdometry(const OdometryOptions& options = {});
  ~VisualOdometry();

  /// Processes the next frame. Bad frames (empty, mismatched sizes) throw InputError naming the
  /// frame; frames without usable data are registered by the fallback and reported.
  OdometryFrameResult Process(const Frame& frame);

  /// Calls `observer` after every later frame (not owned: it must outlive the odometry or be
  /// removed first). Observers run in the order they were added.
  void AddObserver(OdometryObserver* observer);
  void RemoveObserver(OdometryObserver* observer);

  /// Moves keyframes to new estimates T_world_camera (the backend's optimised window): the stored
  /// keyframes and, for those still in the covisibility window, the references later frames are
  /// registered to, so the next poses follow. Unknown ids throw InputError (nothing changed).
  void SetKeyframePoses(const std::vector<std::pair<int, Pose3>>& T_world_keyframe);

  const std::vector<OdometryKeyframe>& Keyframes() const;
  const KeyframeStore& keyframe_store() const;
  const OdometryOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn
