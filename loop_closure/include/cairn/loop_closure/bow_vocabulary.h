#pragma once
// The bag-of-visual-words baseline (what ORB-SLAM's DBoW2 and RTAB-Map do), on the frontend's
// descriptors: a flat vocabulary from OpenCV's BOWKMeansTrainer, each keyframe's word histogram
// from BOWImgDescriptorExtractor, tf-idf weighted and L2-normalised; two keyframes score the
// cosine of their vectors. The vocabulary is trained on a sequence other than the one evaluated.
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cairn {

struct BowTrainingOptions {
  int words = 500;              // k-means clusters, >= 2
  int max_descriptors = 40000;  // evenly subsampled from the training set, >= words
  int iterations = 15;          // k-means iterations (one attempt, k-means++ seeding)
};

class BowVocabulary {
 public:
  /// Trains on the descriptors of a training sequence's images (one matrix per image, all of
  /// one type: CV_32F, or CV_8U binary descriptors, clustered as 0-255 values per byte). Throws
  /// InputError for no descriptors, mixed types or widths.
  static BowVocabulary Train(const std::vector<cv::Mat>& descriptors_per_image,
                             const BowTrainingOptions& options = {});
  /// Reads / writes OpenCV's FileStorage (YAML or XML by extension); InputError naming the file.
  static BowVocabulary Load(const std::string& path);
  void Save(const std::string& path) const;

  int Words() const { return words_.rows; }
  int DescriptorType() const { return descriptor_type_; }  // of the training descriptors
  int DescriptorWidth() const { return words_.cols; }

  /// The tf-idf vector of one image's descriptors (1 x Words(), CV_32F, unit L2 norm; all zero
  /// for no descriptors). Throws InputError for descriptors of another type or width.
  cv::Mat Describe(const cv::Mat& descriptors) const;

  /// Cosine similarity of two Describe() vectors, in [0, 1].
  static double Score(const cv::Mat& a, const cv::Mat& b);

 private:
  cv::Mat words_;  // CV_32F, one word per row
  cv::Mat idf_;    // CV_32F, 1 x words: log(N / n_w) over the training images
  int descriptor_type_ = CV_32F;
};

}  // namespace cairn
