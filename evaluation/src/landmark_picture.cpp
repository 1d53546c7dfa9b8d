#include "cairn/evaluation/landmark_picture.h"

#include <algorithm>
#include <map>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cairn::evaluation {
namespace {

constexpr int kBarHeight = 40;     // caption bar, pixels (two text lines)
constexpr int kLegendHeight = 26;  // legend strip, pixels
const cv::Scalar kAgree(60, 220, 60), kDisagree(40, 40, 230), kDropped(150, 150, 150);
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0);

cv::Scalar ClusterColour(int cluster) {
  // Well-separated hues (golden-angle steps), full saturation.
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar((cluster * 47) % 180, 230, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

cv::Mat ColourImage(const Frame& f) {
  cv::Mat bgr;
  if (f.image.channels() == 1)
    cv::cvtColor(f.image, bgr, cv::COLOR_GRAY2BGR);
  else
    bgr = f.image.clone();
  return bgr;
}

void Text(cv::Mat& canvas, const std::string& text, cv::Point at, double scale = 0.45,
          const cv::Scalar& colour = kWhite) {
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// A label on a dark box in a panel's top-left corner.
void PanelLabel(cv::Mat& canvas, const cv::Point& corner, const std::string& text) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
  cv::rectangle(canvas, cv::Rect(corner.x, corner.y, size.width + 12, size.height + 12),
                cv::Scalar(30, 30, 30), cv::FILLED);
  Text(canvas, text, {corner.x + 6, corner.y + size.height + 5}, 0.5);
}

// The colour of cluster `id`: by `same_as` (a frame's cluster matched to a keyframe's takes the
// keyframe cluster's colour, so one landmark has one colour in both panels), else its own.
cv::Scalar ColourOf(int id, const std::map<int, int>& same_as) {
  const auto it = same_as.find(id);
  return ClusterColour(it != same_as.end() ? it->second : id + 1000);
}

// Keypoints (outside clusters: small grey; in a cluster: the cluster's colour, circles or, when
// dense, dots) and the cluster outlines (landmarks thick, weak clusters thin).
void DrawClusters(cv::Mat& canvas, const cv::Point2f& offset, const FeatureSet& features,
                  const std::vector<LandmarkCluster>& clusters, std::size_t dense_keypoints,
                  const std::map<int, int>& same_as) {
  std::vector<int> cluster_of(features.size(), -1);
  std::size_t clustered = 0;
  for (const LandmarkCluster& c : clusters)
    for (int k : c.keypoints)
      if (k >= 0 && k < static_cast<int>(features.size())) cluster_of[k] = c.id, ++clustered;
  const bool dense = clustered > dense_keypoints;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const cv::Point2f p(features.keypoints[i].pixel.x() + offset.x,
                        features.keypoints[i].pixel.y() + offset.y);
    if (cluster_of[i] < 0)
      cv::circle(canvas, p, 1, kDropped, cv::FILLED, cv::LINE_AA);
    else if (dense)
      cv::circle(canvas, p, 1, ColourOf(cluster_of[i], same_as), cv::FILLED, cv::LINE_AA);
    else
      cv::circle(canvas, p, 3, ColourOf(cluster_of[i], same_as), 1, cv::LINE_AA);
  }
  for (const LandmarkCluster& c : clusters) {
    std::vector<cv::Point> polygon;
    for (const cv::Point2f& p : c.boundary)
      polygon.emplace_back(static_cast<int>(p.x + offset.x), static_cast<int>(p.y + offset.y));
    if (polygon.size() < 2) continue;
    if (!c.weak)  // a dark rim under the landmark's outline keeps it visible on any background
      cv::polylines(canvas, polygon, true, kBlack, 4, cv::LINE_AA);
    cv::polylines(canvas, polygon, true, ColourOf(c.id, same_as), c.weak ? 1 : 2, cv::LINE_AA);
  }
}

// Which matches to draw: every disagreeing one first, then an even sample of the rest, at most
// `budget` in all.
std::vector<std::size_t> MatchesToDraw(const std::vector<bool>& agrees, std::size_t budget) {
  std::vector<std::size_t> disagree, agree, drawn;
  for (std::size_t i = 0; i < agrees.size(); ++i) (agrees[i] ? agree : disagree).push_back(i);
  for (std::size_t i = 0; i < disagree.size() && drawn.size() < budget; ++i)
    drawn.push_back(disagree[i]);
  const std::size_t left = budget - drawn.size();
  if (agree.size() <= left) {
    drawn.insert(drawn.end(), agree.begin(), agree.end());
  } else {
    for (std::size_t k = 0; k < left; ++k) drawn.push_back(agree[k * agree.size() / left]);
  }
  return drawn;
}

// The legend strip along the bottom of the canvas: each symbol, then its text, left to right.
void DrawLegend(cv::Mat& canvas) {
  const int y0 = canvas.rows - kLegendHeight;
  cv::rectangle(canvas, cv::Rect(0, y0, canvas.cols, kLegendHeight), cv::Scalar(20, 20, 20),
                cv::FILLED);
  const int y = y0 + 17;
  int x = 8;
  auto entry = [&](const std::string& text, const auto& draw_symbol) {
    draw_symbol(x);
    Text(canvas, text, {x + 24, y}, 0.4);
    int baseline = 0;
    x += 24 + cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &baseline).width + 18;
  };
  entry("keypoint in a landmark (one colour per landmark, in both panels)", [&](int at) {
    cv::circle(canvas, {at + 9, y - 4}, 3, ClusterColour(3), 1, cv::LINE_AA);
  });
  entry("keypoint outside", [&](int at) {
    cv::circle(canvas, {at + 9, y - 4}, 1, kDropped, cv::FILLED, cv::LINE_AA);
  });
  entry("outline (thin: weak cluster)", [&](int at) {
    cv::line(canvas, {at, y - 4}, {at + 18, y - 4}, ClusterColour(5), 2, cv::LINE_AA);
  });
  entry("match agreeing with the registration", [&](int at) {
    cv::line(canvas, {at, y - 4}, {at + 18, y - 4}, kAgree, 1, cv::LINE_AA);
  });
  entry("disagreeing", [&](int at) {
    cv::line(canvas, {at, y - 4}, {at + 18, y - 4}, kDisagree, 1, cv::LINE_AA);
  });
}

}  // namespace

LandmarkPicture DrawLandmarkPicture(const Frame& frame, std::size_t frame_index,
                                    const OdometryFrameDetail& detail,
                                    const ReferenceView& reference,
                                    const LandmarkPictureOptions& options) {
  LandmarkPicture picture;
  const cv::Mat left = ColourImage(frame);
  cv::Mat canvas(left.rows + kBarHeight + kLegendHeight, 2 * left.cols, CV_8UC3, kBlack);
  const cv::Point2f left_offset(0, kBarHeight);
  const cv::Point2f right_offset(static_cast<float>(left.cols), kBarHeight);
  left.copyTo(canvas(cv::Rect(0, kBarHeight, left.cols, left.rows)));
  std::map<int, int> frame_colours, keyframe_colours;  // cluster id -> colour key
  if (reference.keyframe) {
    for (const LandmarkCluster& c : reference.keyframe->clusters) keyframe_colours[c.id] = c.id;
    const std::vector<LandmarkCluster>& kf_clusters = reference.keyframe->clusters;
    for (const ClusterMatch& m : detail.cluster_matches.clusters)  // indices into the clusters
      if (m.cluster_a >= 0 && m.cluster_a < static_cast<int>(detail.clusters.size()) &&
          m.cluster_b >= 0 && m.cluster_b < static_cast<int>(kf_clusters.size()))
        frame_colours[detail.clusters[static_cast<std::size_t>(m.cluster_a)].id] =
            kf_clusters[static_cast<std::size_t>(m.cluster_b)].id;
  }
  DrawClusters(canvas, left_offset, detail.features, detail.clusters, options.dense_keypoints,
               frame_colours);
  const int landmarks = LandmarkCount(detail.clusters);
  std::string caption =
      "frame " + std::to_string(frame_index) + ": " + std::to_string(landmarks) + " landmarks (+" +
      std::to_string(static_cast<int>(detail.clusters.size()) - landmarks) + " weak clusters), " +
      std::to_string(detail.clustering.keypoints_kept) + " keypoints kept, " +
      std::to_string(detail.clustering.keypoints_dropped) + " dropped";
  std::string second_line;
  if (reference.frame && reference.keyframe) {
    ColourImage(*reference.frame)
        .copyTo(canvas(cv::Rect(left.cols, kBarHeight, left.cols, left.rows)));
    const OdometryKeyframe& kf = *reference.keyframe;
    DrawClusters(canvas, right_offset, kf.features, kf.clusters, options.dense_keypoints,
                 keyframe_colours);
    const std::vector<KeypointMatch> matches = detail.cluster_matches.AllMatches();
    std::vector<bool> agrees(matches.size(), false);
    for (int i : detail.inlier_matches)
      if (i >= 0 && i < static_cast<int>(matches.size()))
        agrees[static_cast<std::size_t>(i)] = true;
    // The lines on an overlay blended at 70 %, so the images stay readable beneath them.
    cv::Mat overlay = canvas.clone();
    const std::vector<std::size_t> drawn = MatchesToDraw(agrees, options.max_matches);
    for (std::size_t i : drawn) {
      const Keypoint& a = detail.features.keypoints[static_cast<std::size_t>(matches[i].a)];
      const Keypoint& b = kf.features.keypoints[static_cast<std::size_t>(matches[i].b)];
      cv::line(overlay, cv::Point2f(a.pixel.x() + left_offset.x, a.pixel.y() + left_offset.y),
               cv::Point2f(b.pixel.x() + right_offset.x, b.pixel.y() + right_offset.y),
               agrees[i] ? kAgree : kDisagree, 1, cv::LINE_AA);
    }
    cv::addWeighted(overlay, 0.7, canvas, 0.3, 0.0, canvas);
    picture.matches = matches.size();
    picture.matches_drawn = drawn.size();
    caption += "; " + std::to_string(detail.cluster_matches.clusters.size()) +
               " clusters matched to keyframe " + std::to_string(detail.reference_keyframe) +
               " (frame " + std::to_string(reference.frame_index) + "), " +
               std::to_string(detail.inlier_matches.size()) + "/" + std::to_string(matches.size()) +
               " matches agree with the registration";
    second_line = drawn.size() < matches.size()
                      ? "drawn: " + std::to_string(drawn.size()) + " of the " +
                            std::to_string(matches.size()) + " matches (all disagreeing first)"
                      : "drawn: all " + std::to_string(matches.size()) + " matches";
    PanelLabel(canvas, {left.cols + 6, kBarHeight + 6},
               "keyframe " + std::to_string(detail.reference_keyframe) + " (frame " +
                   std::to_string(reference.frame_index) + ", the reference)");
  } else {
    caption += " (first keyframe: nothing to match)";
    PanelLabel(canvas, {left.cols + 6, kBarHeight + 6}, "no reference keyframe");
  }
  PanelLabel(canvas, {6, kBarHeight + 6}, "frame " + std::to_string(frame_index) + " (current)");
  cv::rectangle(canvas, cv::Rect(0, 0, canvas.cols, kBarHeight), kBlack, cv::FILLED);
  Text(canvas, caption, {6, 16});
  if (!second_line.empty()) Text(canvas, second_line, {6, 34}, 0.45, cv::Scalar(200, 200, 200));
  DrawLegend(canvas);
  picture.image = canvas;
  picture.caption = caption;
  return picture;
}

}  // namespace cairn::evaluation
