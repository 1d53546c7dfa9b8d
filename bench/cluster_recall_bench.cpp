// Landmark cluster recall on the synthetic sequences, with a breakdown of why clusters of the
// overlap were not matched (seed 000 Sect. 4.2: matched clusters / clusters in the overlap of two
// views, 85 % for clusters against 42 % for single keypoints).
//
//   cairn_cluster_recall_bench [--frames N] [--limit M] [--trajectory traverse|loop] [--sensor
//   MODEL]
//
// Runs the visual odometry with its defaults over the first M (default N) frames of each N-frame
// sequence (the recall it reports is the one cairn_odometry_bench reports) and, for every frame,
// classifies each cluster of the frame that lies in the overlap with its keyframe by what happened
// to it (truth: the synthetic object ids and poses):
//   matched_right / matched_wrong        the association the matcher made;
//   no_cluster_in_b                      the object has no cluster in the keyframe;
//   few_true_pairs                       < 3 of its keypoints have a detected counterpart (within
//                                        4 px of the true projection) in a keyframe cluster on its
//                                        object;
//   ratio_test                           >= 3 true pairs, but < 3 of them survive a ratio test over
//                                        every clustered keypoint of the keyframe (the global test;
//                                        the matcher's default tests within cluster pairs instead);
//   votes_split_or_not_mutual            the rest: >= 3 right global ratio matches, not associated
//                                        (votes went elsewhere, the partner preferred another
//                                        cluster, or the rigid check rejected them).
// Also: clusters per object per frame (fragmentation), the objects with keypoints that have a
// cluster (coverage), keypoints per cluster, clustering time. --segments --global-ratio --no-rigid
// --no-guided is the clustering and matching before the region connectivity (for before/after in
// one run); --no-guided alone leaves out the guided second pass (MatchClustersWithMotion; the
// appearance_cluster_recall of a default run is the first pass's recall);
// --purity measures cluster purity on eight views of the loop as tests/frontend do.
// One JSON object per sequence on stdout.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/datasets/synthetic/sensor_models.h"
#include "cairn/datasets/synthetic/sequence.h"
#include "cairn/datasets/synthetic/trajectories.h"
#include "cairn/evaluation/landmark_recall.h"
#include "cairn/evaluation/recall_observer.h"
#include "cairn/frontend/cluster_matching.h"
#include "cairn/frontend/depth_clusters.h"
#include "cairn/frontend/features.h"
#include "cairn/frontend/frame_detail_observer.h"
#include "cairn/frontend/visual_odometry.h"
#include "synthetic_bench_source.h"

namespace {

struct Breakdown {
  int in_overlap = 0, matched_right = 0, matched_wrong = 0, no_cluster_in_b = 0, few_true_pairs = 0,
      ratio_test = 0, votes_split_or_not_mutual = 0;
  // no_cluster_in_b by what became of the object's keypoints in b: most in a cluster of another
  // object (merged), most in no cluster (unclustered), or fewer than 6 keypoints on it (few).
  int no_cluster_merged = 0, no_cluster_unclustered = 0, no_cluster_few_keypoints = 0;
  double keypoints_sum = 0;     // keypoints of the overlap clusters
  double true_pairs_sum = 0;    // of those, with a counterpart in a keyframe cluster on the object
  double ratio_pairs_sum = 0;   // right ratio-test matches among them
  int cluster_frames = 0;       // (frame, object) pairs with at least one cluster
  int clusters_on_objects = 0;  // clusters counted in those
  int objects_split = 0;        // (frame, object) pairs with more than one cluster
  int objects_with_keypoints =
      0;                      // (frame, object) pairs with >= 3 foreground keypoints with depth
  int objects_clustered = 0;  // of those, with a cluster
  double object_keypoints_clustered =
      0;  // of those, fraction of the object's keypoints in its clusters (sum)
  // By the cluster's keypoint count (3-5, 6-9, 10-19, >= 20): clusters in the overlap, matched
  // right, no cluster in b, few true pairs.
  int by_size[4][4] = {};
  static int SizeBin(std::size_t keypoints) {
    return keypoints < 6 ? 0 : keypoints < 10 ? 1 : keypoints < 20 ? 2 : 3;
  }
  nlohmann::json Json() const {
    const double n = in_overlap > 0 ? in_overlap : 1;
    nlohmann::json sizes = nlohmann::json::array();
    for (const auto& bin : by_size) sizes.push_back({bin[0], bin[1], bin[2], bin[3]});
    return {
        {"in_overlap", in_overlap},
        {"matched_right", matched_right},
        {"matched_wrong", matched_wrong},
        {"no_cluster_in_b", no_cluster_in_b},
        {"no_cluster_merged", no_cluster_merged},
        {"no_cluster_unclustered", no_cluster_unclustered},
        {"no_cluster_few_keypoints", no_cluster_few_keypoints},
        {"few_true_pairs", few_true_pairs},
        {"ratio_test", ratio_test},
        {"votes_split_or_not_mutual", votes_split_or_not_mutual},
        {"keypoints_per_cluster", keypoints_sum / n},
        {"true_pairs_per_cluster", true_pairs_sum / n},
        {"right_ratio_matches_per_cluster", ratio_pairs_sum / n},
        {"clusters_per_clustered_object",
         cluster_frames > 0 ? double(clusters_on_objects) / cluster_frames : 0},
        {"objects_split_fraction", cluster_frames > 0 ? double(objects_split) / cluster_frames : 0},
        {"object_coverage",
         objects_with_keypoints > 0 ? double(objects_clustered) / objects_with_keypoints : 0},
        {"by_size_overlap_right_nocluster_fewpairs", sizes},
        {"object_keypoints_clustered",
         objects_with_keypoints > 0 ? object_keypoints_clustered / objects_with_keypoints : 0}};
  }
};

bool g_explain = false;  // --explain: one line per unmatched overlap cluster on stderr

std::vector<int> ClusterOf(const std::vector<cairn::LandmarkCluster>& clusters,
                           std::size_t keypoints) {
  std::vector<int> of(keypoints, -1);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    for (int k : clusters[c].keypoints) of[static_cast<std::size_t>(k)] = static_cast<int>(c);
  return of;
}

void Fragmentation(const cairn::FrameTruth& truth, const cairn::FeatureSet& f,
                   const std::vector<cairn::LandmarkCluster>& c, const cv::Mat& foreground,
                   Breakdown* out) {
  std::map<int, int> per_object;
  for (const auto& cluster : c) ++per_object[cairn::evaluation::MajorityObject(truth, f, cluster)];
  // Coverage: objects with >= 3 foreground keypoints with depth, and how many of those are
  // clustered.
  const std::vector<int> cluster_of = ClusterOf(c, f.size());
  std::map<int, std::pair<int, int>> keypoints_on;  // object -> (keypoints, clustered)
  for (std::size_t k = 0; k < f.size(); ++k) {
    const cairn::Keypoint& kp = f.keypoints[k];
    const int u = static_cast<int>(std::lround(kp.pixel.x())),
              v = static_cast<int>(std::lround(kp.pixel.y()));
    if (!kp.has_depth || foreground.at<unsigned char>(v, u) == 0) continue;
    auto& [all, clustered] = keypoints_on[cairn::evaluation::ObjectAt(truth, kp.pixel)];
    ++all;
    clustered += cluster_of[k] >= 0 ? 1 : 0;
  }
  for (const auto& [object, counts] : keypoints_on) {
    if (object == 0 || counts.first < 3) continue;
    ++out->objects_with_keypoints;
    out->objects_clustered += per_object.count(object) != 0 ? 1 : 0;
    out->object_keypoints_clustered += static_cast<double>(counts.second) / counts.first;
  }
  for (const auto& [object, n] : per_object) {
    ++out->cluster_frames;
    out->clusters_on_objects += n;
    out->objects_split += n > 1 ? 1 : 0;
  }
}

// Classifies the clusters of view a (the current frame) in the overlap with b (its keyframe).
void Classify(const cairn::Frame& fa, const cairn::FrameTruth& ta, const cairn::FeatureSet& a,
              const std::vector<cairn::LandmarkCluster>& ca, const cairn::Frame& fb,
              const cairn::FrameTruth& tb, const cairn::FeatureSet& b,
              const std::vector<cairn::LandmarkCluster>& cb,
              const cairn::ClusterMatchResult& matches, const cairn::ClusterMatchOptions& options,
              Breakdown* out) {
  const std::vector<int> cluster_of_b = ClusterOf(cb, b.size());
  std::vector<int> object_of_b(cb.size());
  for (std::size_t c = 0; c < cb.size(); ++c)
    object_of_b[c] = cairn::evaluation::MajorityObject(tb, b, cb[c]);
  std::vector<int> subset_a, subset_b;
  for (const auto& c : ca) subset_a.insert(subset_a.end(), c.keypoints.begin(), c.keypoints.end());
  for (const auto& c : cb) subset_b.insert(subset_b.end(), c.keypoints.begin(), c.keypoints.end());
  std::map<int, int> ratio_partner;
  if (!subset_a.empty() && !subset_b.empty())
    for (const auto& m :
         cairn::MatchKeypoints(a, subset_a, b, subset_b, options.ratio, options.flann_checks))
      ratio_partner[m.a] = m.b;
  std::map<int, int> partner;
  for (const auto& m : matches.clusters) partner[m.cluster_a] = m.cluster_b;
  for (std::size_t c = 0; c < ca.size(); ++c) {
    if (ca[c].weak) continue;  // no landmark: the recall counts landmarks only
    const int object = cairn::evaluation::MajorityObject(ta, a, ca[c]);
    int visible = 0, true_pairs = 0, ratio_right = 0;
    for (int k : ca[c].keypoints) {
      const auto uv =
          cairn::evaluation::TrueProjection(ta, a.keypoints[static_cast<std::size_t>(k)], fb, tb);
      if (!uv) continue;
      ++visible;
      bool has_pair = false;
      for (int kb : subset_b)
        if (object_of_b[static_cast<std::size_t>(cluster_of_b[static_cast<std::size_t>(kb)])] ==
                object &&
            (b.keypoints[static_cast<std::size_t>(kb)].pixel - *uv).norm() <= 4.0F)
          has_pair = true;
      true_pairs += has_pair ? 1 : 0;
      const auto it = ratio_partner.find(k);
      if (it != ratio_partner.end() &&
          (b.keypoints[static_cast<std::size_t>(it->second)].pixel - *uv).norm() <= 4.0F)
        ++ratio_right;
    }
    if (object == 0 || 2 * visible <= static_cast<int>(ca[c].keypoints.size())) continue;
    ++out->in_overlap;
    out->keypoints_sum += static_cast<double>(ca[c].keypoints.size());
    out->true_pairs_sum += true_pairs;
    out->ratio_pairs_sum += ratio_right;
    const auto it = partner.find(static_cast<int>(c));
    bool object_in_b = false;
    for (int o : object_of_b) object_in_b |= o == object;
    int* bin = out->by_size[Breakdown::SizeBin(ca[c].keypoints.size())];
    ++bin[0];
    if (it != partner.end() && object_of_b[static_cast<std::size_t>(it->second)] == object)
      ++out->matched_right, ++bin[1];
    else if (it != partner.end()) {
      ++out->matched_wrong;
      if (g_explain)
        std::cerr << "matched_wrong frame t=" << fa.timestamp << " keyframe t=" << fb.timestamp
                  << " object " << object << " -> "
                  << object_of_b[static_cast<std::size_t>(it->second)] << " keypoints "
                  << ca[c].keypoints.size() << "\n";
    } else if (!object_in_b) {
      ++out->no_cluster_in_b, ++bin[2];
      int on_object = 0, in_other = 0;
      for (std::size_t kb = 0; kb < b.size(); ++kb) {
        if (cairn::evaluation::ObjectAt(tb, b.keypoints[kb].pixel) != object) continue;
        ++on_object;
        in_other += cluster_of_b[kb] >= 0 ? 1 : 0;
      }
      if (on_object < 6)
        ++out->no_cluster_few_keypoints;
      else if (2 * in_other > on_object)
        ++out->no_cluster_merged;
      else
        ++out->no_cluster_unclustered;
      if (g_explain)
        std::cerr << "no_cluster_in_b frame t=" << fa.timestamp << " keyframe t=" << fb.timestamp
                  << " object " << object << " keypoints " << ca[c].keypoints.size() << "\n";
    } else if (true_pairs < options.min_keypoint_matches) {
      ++out->few_true_pairs, ++bin[3];
      if (g_explain)
        std::cerr << "few_true_pairs frame t=" << fa.timestamp << " keyframe t=" << fb.timestamp
                  << " object " << object << " keypoints " << ca[c].keypoints.size() << " visible "
                  << visible << " true_pairs " << true_pairs << "\n";
    } else if (ratio_right < options.min_keypoint_matches)
      ++out->ratio_test;
    else
      ++out->votes_split_or_not_mutual;
  }
}

// --dump-frame K --dump-prefix P: P_objects.png (object ids in false colour) and P_clusters.png
// (the intensity image with each cluster's keypoints and boundary in its colour) of frame K.
void Dump(const cairn::Frame& frame, const cairn::FrameTruth& truth,
          const cairn::OdometryFrameDetail& d, const std::string& prefix) {
  // Object ids in false colour: the hue from the id (neighbouring ids far apart), 0 black.
  cv::Mat objects(truth.object_ids.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < objects.rows; ++r)
    for (int c = 0; c < objects.cols; ++c) {
      const int id = truth.object_ids.at<int>(r, c);
      if (id != 0)
        objects.at<cv::Vec3b>(r, c) =
            cv::Vec3b(static_cast<unsigned char>((id * 47) % 180),
                      static_cast<unsigned char>(150 + (id * 29) % 106), 255);
    }
  cv::cvtColor(objects, objects, cv::COLOR_HSV2BGR);
  cv::Mat grey = cairn::IntensityImage(frame), canvas;
  cv::cvtColor(grey, canvas, cv::COLOR_GRAY2BGR);
  for (std::size_t c = 0; c < d.clusters.size(); ++c) {
    cv::Mat hue(1, 1, CV_8UC3, cv::Scalar(static_cast<double>((c * 47) % 180), 255, 255)), bgr;
    cv::cvtColor(hue, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b colour = bgr.at<cv::Vec3b>(0, 0);
    const cv::Scalar s(colour[0], colour[1], colour[2]);
    std::vector<cv::Point> polygon;
    for (const cv::Point2f& p : d.clusters[c].boundary)
      polygon.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::polylines(canvas, polygon, true, s, 1);
    cv::polylines(objects, polygon, true, cv::Scalar(255, 255, 255), 1);
    for (int k : d.clusters[c].keypoints) {
      const auto& p = d.features.keypoints[static_cast<std::size_t>(k)].pixel;
      cv::circle(canvas, cv::Point(cvRound(p.x()), cvRound(p.y())), 2, s, -1);
    }
  }
  cv::imwrite(prefix + "_objects.png", objects);
  cv::imwrite(prefix + "_clusters.png", canvas);
}

// --purity: the purity of the clusters on eight views of the loop (as tests/frontend's
// RubbleScenePurity): clusters whose keypoints all lie on one object, and keypoints on their
// cluster's main object.
void Purity(const cairn::DepthClusterOptions& options, cairn::synthetic::SensorModel model) {
  using namespace cairn::synthetic;
  const Scene scene = GenerateRubbleScene(SceneOptions{});
  TrajectoryOptions to;
  to.frames = 240;
  const cairn::Trajectory loop = LoopTrajectory(6.0, to);
  cairn::FeatureOptions depth_options;
  depth_options.sift_contrast_threshold = 0.005;
  depth_options.max_features = 0;
  cairn::FeatureOptions intensity_options;
  intensity_options.max_features = 0;
  const cairn::FeatureDetector depth_detector(depth_options), intensity_detector(intensity_options);
  int clusters = 0, pure = 0, kept = 0, on_main = 0;
  for (std::size_t i = 0; i < loop.size(); i += 30) {
    SensorConfig sensor;
    sensor.model = model;
    const SimulatedFrame simulated = SimulateFrame(scene, SyntheticCamera(640, 480, model),
                                                   loop[i].T_world_body, 0.0, sensor, 7);
    const cairn::Frame& frame = simulated.frame;
    const cv::Mat valid = frame.ValidMask();
    const cairn::FeatureSet depth = depth_detector.Detect(
        cairn::ForegroundDepthGrey(frame, options), {}, frame.depth, valid, frame.camera);
    const cairn::FeatureSet intensity = intensity_detector.Detect(cairn::IntensityImage(frame), {},
                                                                  frame.depth, valid, frame.camera);
    for (const auto& c : cairn::ClusterLandmarks(frame, depth, intensity, options)) {
      std::map<int, int> count;
      for (int k : c.keypoints)
        ++count[cairn::evaluation::ObjectAt(
            simulated.truth, intensity.keypoints[static_cast<std::size_t>(k)].pixel)];
      int most = 0;
      for (const auto& [id, n] : count) most = std::max(most, n);
      ++clusters;
      pure += count.size() == 1 ? 1 : 0;
      kept += static_cast<int>(c.keypoints.size());
      on_main += most;
    }
  }
  std::cout << nlohmann::json{{"purity", ToString(model)},
                              {"clusters", clusters},
                              {"pure", clusters > 0 ? double(pure) / clusters : 0},
                              {"keypoints_on_main_object", kept > 0 ? double(on_main) / kept : 0}}
                   .dump()
            << std::endl;
}

void Run(std::size_t frames, std::size_t limit, const std::string& trajectory_name,
         cairn::synthetic::SensorModel model, const cairn::OdometryOptions& options,
         long dump_frame, const std::string& dump_prefix) {
  using namespace cairn::synthetic;
  const Scene scene = GenerateRubbleScene(SceneOptions{});
  const SyntheticSource source = RubbleBenchSequence(scene, trajectory_name, frames, model);
  const cairn::Trajectory& truth = source.trajectory();
  cairn::VisualOdometry odometry(options);
  cairn::evaluation::RecallObserver recall(options);
  cairn::FrameDetailObserver detail(options.ransac.inlier_threshold_m);
  odometry.AddObserver(&recall);
  odometry.AddObserver(&detail);
  std::map<int, SimulatedFrame> keyframe_frames;
  cairn::evaluation::RecallCounts cluster_recall, keypoint_recall, appearance_recall;
  Breakdown breakdown;
  double cluster_ms = 0, clustered_frames = 0, clusters = 0, match_ms = 0;
  const std::size_t n = std::min(limit, truth.size());
  for (std::size_t i = 0; i < n; ++i) {
    const SimulatedFrame simulated = source.FrameAt(i);
    const cairn::Frame& frame = simulated.frame;
    recall.Expect(simulated.truth);
    const cairn::OdometryFrameResult r = odometry.Process(frame);
    const cairn::evaluation::FrameRecall& frame_recall = recall.Last();
    if (frame_recall.cluster) cluster_recall += *frame_recall.cluster;
    if (frame_recall.keypoint) keypoint_recall += *frame_recall.keypoint;
    appearance_recall += frame_recall.appearance_cluster.value_or(
        frame_recall.cluster.value_or(cairn::evaluation::RecallCounts{}));
    if (r.times.cluster > 0) cluster_ms += r.times.cluster, ++clustered_frames;
    match_ms += r.times.match;
    const cairn::OdometryFrameDetail& d = detail.Last();
    clusters += static_cast<double>(d.clusters.size());
    if (static_cast<long>(i) == dump_frame) Dump(frame, simulated.truth, d, dump_prefix);
    Fragmentation(simulated.truth, d.features, d.clusters,
                  cairn::DepthForegroundMask(frame, options.clusters), &breakdown);
    if (d.reference_keyframe >= 0 && keyframe_frames.count(d.reference_keyframe) != 0) {
      const cairn::OdometryKeyframe& kf =
          odometry.Keyframes()[static_cast<std::size_t>(d.reference_keyframe)];
      const SimulatedFrame& reference = keyframe_frames.at(d.reference_keyframe);
      Classify(frame, simulated.truth, d.features, d.clusters, reference.frame, reference.truth,
               kf.features, kf.clusters, d.cluster_matches, options.matching, &breakdown);
    }
    if (r.is_keyframe) keyframe_frames[odometry.Keyframes().back().id] = simulated;
    if (!g_explain)
      std::cerr << "\r" << trajectory_name << " " << ToString(model) << " " << i + 1 << "/" << n
                << std::flush;
  }
  std::cerr << "\n";
  std::cout << nlohmann::json{{"synthetic", trajectory_name},
                              {"sensor", ToString(model)},
                              {"frames", n},
                              {"keyframes", odometry.Keyframes().size()},
                              {"clusters_per_frame", clusters / static_cast<double>(n)},
                              {"cluster_recall", cluster_recall.Recall()},
                              {"cluster_precision", cluster_recall.Precision()},
                              {"cluster_in_overlap", cluster_recall.in_overlap},
                              {"appearance_cluster_recall", appearance_recall.Recall()},
                              {"appearance_cluster_precision", appearance_recall.Precision()},
                              {"keypoint_recall", keypoint_recall.Recall()},
                              {"keypoint_precision", keypoint_recall.Precision()},
                              {"cluster_ms_per_clustered_frame",
                               clustered_frames > 0 ? cluster_ms / clustered_frames : 0},
                              {"match_ms_per_frame", match_ms / static_cast<double>(n)},
                              {"breakdown", breakdown.Json()}}
                   .dump()
            << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t frames = 300, limit = 0;
  std::string only_trajectory, only_sensor;
  cairn::OdometryOptions options;
  long dump_frame = -1;
  bool purity = false;
  std::string dump_prefix = "cluster_recall";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--frames")
      frames = std::stoul(next());
    else if (arg == "--limit")
      limit = std::stoul(next());
    else if (arg == "--trajectory")
      only_trajectory = next();
    else if (arg == "--sensor")
      only_sensor = next();
    // Experiments with the clustering and matching settings.
    else if (arg == "--ratio")
      options.matching.ratio = std::stof(next());
    else if (arg == "--max-features")
      options.features.max_features = std::stoi(next());
    else if (arg == "--priority-features")
      options.features.priority_features = std::stoi(next());
    else if (arg == "--priority-candidates")
      options.features.priority_candidates = std::stoi(next());
    else if (arg == "--spread-cell")
      options.features.spread_cell_px = std::stoi(next());
    else if (arg == "--sift-contrast")
      options.features.sift_contrast_threshold = std::stod(next());
    else if (arg == "--depth-sift-contrast")
      options.depth_sift_contrast_threshold = std::stod(next());
    else if (arg == "--purity")
      purity = true;
    else if (arg == "--explain")
      g_explain = true;
    else if (arg == "--plane-max-behind")
      options.clusters.support_plane_max_behind_fraction = std::stof(next());
    else if (arg == "--dump-frame")
      dump_frame = std::stol(next());
    else if (arg == "--dump-prefix")
      dump_prefix = next();
    else if (arg == "--segments")
      options.clusters.connectivity = cairn::ClusterConnectivity::kSegments;
    else if (arg == "--crease")
      options.clusters.region_crease_threshold = std::stof(next());
    else if (arg == "--region-search")
      options.clusters.region_search_px = std::stoi(next());
    else if (arg == "--crease-sigma")
      options.clusters.region_crease_sigma_px = std::stod(next());
    else if (arg == "--region-step")
      options.clusters.region_step_m = std::stof(next());
    else if (arg == "--region-step-per-m2")
      options.clusters.region_step_per_m2 = std::stof(next());
    else if (arg == "--min-keypoints")
      options.clusters.min_cluster_keypoints = std::stoi(next());
    else if (arg == "--min-area")
      options.clusters.region_min_area_px = std::stoi(next());
    else if (arg == "--clearance")
      options.clusters.keypoint_clearance_px = std::stoi(next());
    else if (arg == "--concave-creases")
      options.clusters.region_crease_concave_only = true;
    else if (arg == "--min-weak-keypoints")
      options.clusters.min_weak_cluster_keypoints = std::stoi(next());
    else if (arg == "--neck")
      options.clusters.region_neck_px = std::stoi(next());
    else if (arg == "--regions-without-members")
      options.clusters.region_requires_depth_members = false;
    else if (arg == "--regions-need-members")
      options.clusters.region_requires_depth_members = true;
    else if (arg == "--no-guided")
      options.guided_cluster_matching = false;
    else if (arg == "--guided-ratio")
      options.guided_matching.ratio = std::stof(next());
    else if (arg == "--guided-window")
      options.guided_matching.window_px = std::stof(next());
    else if (arg == "--guided-depth")
      options.guided_matching.depth_tolerance_m = std::stod(next());
    else if (arg == "--guided-distance-factor")
      options.guided_matching.max_distance_factor = std::stof(next());
    else if (arg == "--guided-no-mutual")
      options.guided_matching.mutual_clusters = false;
    else if (arg == "--guided-one-to-one")
      options.guided_matching.share_clusters_of_b = false;
    else if (arg == "--keyframe-min-matches")
      options.keyframe_min_matches = std::stoi(next());
    else if (arg == "--no-rigid")
      options.matching.rigid_check_threshold_m = 0;
    else if (arg == "--global-ratio")
      options.matching.ratio_within_cluster_pairs = false;
    else if (arg == "--no-mutual")
      options.matching.mutual_clusters = false;
    else if (arg == "--min-connections")
      options.clusters.min_connections = std::stoi(next());
    else if (arg == "--no-step-rms") {
      options.clusters.segment.step_threshold_m = options.clusters.segment.step_threshold_relative =
          0;
      options.clusters.segment.rms_threshold_m = options.clusters.segment.rms_threshold_relative =
          0;
    } else {
      std::cerr << "usage: cairn_cluster_recall_bench [--frames N] [--limit M] [--trajectory "
                   "traverse|loop] "
                   "[--sensor kinect|structured-light]\n";
      return 2;
    }
  }
  if (limit == 0) limit = frames;
  if (purity) {
    for (auto model :
         {cairn::synthetic::SensorModel::kNone, cairn::synthetic::SensorModel::kKinect})
      Purity(options.clusters, model);
    return 0;
  }
  using cairn::synthetic::SensorModel;
  for (const char* trajectory : {"traverse", "loop"}) {
    if (!only_trajectory.empty() && only_trajectory != trajectory) continue;
    for (SensorModel model : {SensorModel::kKinect, SensorModel::kStructuredLight}) {
      if (!only_sensor.empty() && only_sensor != cairn::synthetic::ToString(model)) continue;
      Run(frames, limit, trajectory, model, options, dump_frame, dump_prefix);
    }
  }
  return 0;
}
