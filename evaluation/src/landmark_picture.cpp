#include "cairn/evaluation/landmark_picture.h"

#include <vector>

#include <opencv2/imgproc.hpp>

namespace cairn::evaluation {
namespace {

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

// Draws keypoints (dropped: small grey; in a cluster: the cluster's colour) and cluster boundaries.
void DrawClusters(cv::Mat& canvas, const cv::Point2f& offset, const FeatureSet& features,
                  const std::vector<LandmarkCluster>& clusters) {
  std::vector<int> cluster_of(features.size(), -1);
  for (const LandmarkCluster& c : clusters)
    for (int k : c.keypoints) cluster_of[k] = c.id;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const cv::Point2f p(features.keypoints[i].pixel.x() + offset.x,
                        features.keypoints[i].pixel.y() + offset.y);
    if (cluster_of[i] < 0)
      cv::circle(canvas, p, 1, cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
    else
      cv::circle(canvas, p, 3, ClusterColour(cluster_of[i]), 1, cv::LINE_AA);
  }
  for (const LandmarkCluster& c : clusters) {
    std::vector<cv::Point> polygon;
    for (const cv::Point2f& p : c.boundary)
      polygon.emplace_back(static_cast<int>(p.x + offset.x), static_cast<int>(p.y + offset.y));
    // Weak clusters (partners of landmarks, no landmarks of their own) with a thin outline.
    if (polygon.size() >= 2)
      cv::polylines(canvas, polygon, true, ClusterColour(c.id), c.weak ? 1 : 2, cv::LINE_AA);
  }
}

}  // namespace

LandmarkPicture DrawLandmarkPicture(const Frame& frame, std::size_t frame_index,
                                    const OdometryFrameDetail& detail,
                                    const ReferenceView& reference) {
  cv::Mat left = ColourImage(frame);
  cv::Mat canvas(left.rows, 2 * left.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  left.copyTo(canvas(cv::Rect(0, 0, left.cols, left.rows)));
  DrawClusters(canvas, {0, 0}, detail.features, detail.clusters);
  const cv::Point2f right_offset(static_cast<float>(left.cols), 0);
  const int landmarks = LandmarkCount(detail.clusters);
  std::string caption =
      "frame " + std::to_string(frame_index) + ": " + std::to_string(landmarks) + " landmarks (+" +
      std::to_string(static_cast<int>(detail.clusters.size()) - landmarks) + " weak clusters), " +
      std::to_string(detail.clustering.keypoints_kept) + " keypoints kept, " +
      std::to_string(detail.clustering.keypoints_dropped) + " dropped";
  if (reference.frame && reference.keyframe) {
    ColourImage(*reference.frame).copyTo(canvas(cv::Rect(left.cols, 0, left.cols, left.rows)));
    const OdometryKeyframe& kf = *reference.keyframe;
    DrawClusters(canvas, right_offset, kf.features, kf.clusters);
    const std::vector<KeypointMatch> matches = detail.cluster_matches.AllMatches();
    std::vector<bool> inlier(matches.size(), false);
    for (int i : detail.inlier_matches)
      if (i >= 0 && i < static_cast<int>(matches.size())) inlier[i] = true;
    for (std::size_t i = 0; i < matches.size(); ++i) {
      const Keypoint& a = detail.features.keypoints[matches[i].a];
      const Keypoint& b = kf.features.keypoints[matches[i].b];
      cv::line(canvas, cv::Point2f(a.pixel.x(), a.pixel.y()),
               cv::Point2f(b.pixel.x() + right_offset.x, b.pixel.y()),
               inlier[i] ? cv::Scalar(60, 220, 60) : cv::Scalar(40, 40, 230), 1, cv::LINE_AA);
    }
    caption += "; " + std::to_string(detail.cluster_matches.clusters.size()) +
               " clusters matched to keyframe " + std::to_string(detail.reference_keyframe) +
               " (frame " + std::to_string(reference.frame_index) + "), " +
               std::to_string(detail.inlier_matches.size()) + "/" + std::to_string(matches.size()) +
               " matches kept by RANSAC";
  } else {
    caption += " (first keyframe: nothing to match)";
  }
  cv::rectangle(canvas, cv::Rect(0, 0, canvas.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(canvas, caption, {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
  return {canvas, caption};
}

}  // namespace cairn::evaluation
