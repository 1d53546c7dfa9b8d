#include "cairn/loop_closure/bow_vocabulary.h"

#include <cmath>

#include <opencv2/features2d.hpp>

#include "cairn/graph/error.h"

namespace cairn {

namespace {

cv::Mat AsFloat(const cv::Mat& descriptors) {
  if (descriptors.type() == CV_32F) return descriptors;
  cv::Mat f;
  descriptors.convertTo(f, CV_32F);
  return f;
}

// The word of each descriptor (nearest centre, L2).
std::vector<int> NearestWords(const cv::Mat& words, const cv::Mat& descriptors) {
  std::vector<int> out;
  if (descriptors.empty()) return out;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<cv::DMatch> matches;
  matcher.match(AsFloat(descriptors), words, matches);
  for (const cv::DMatch& m : matches) out.push_back(m.trainIdx);
  return out;
}

}  // namespace

BowVocabulary BowVocabulary::Train(const std::vector<cv::Mat>& descriptors_per_image,
                                   const BowTrainingOptions& options) {
  if (options.words < 2 || options.max_descriptors < options.words || options.iterations < 1)
    throw InputError("bag of words: words >= 2, max_descriptors >= words, iterations >= 1");
  int type = -1, width = -1, total = 0;
  for (const cv::Mat& d : descriptors_per_image) {
    if (d.empty()) continue;
    if (type < 0) {
      type = d.type();
      width = d.cols;
    }
    if (d.type() != type || d.cols != width)
      throw InputError("bag of words: the training descriptors differ in type or width");
    total += d.rows;
  }
  if (total < options.words)
    throw InputError("bag of words: " + std::to_string(total) + " training descriptors for " +
                     std::to_string(options.words) + " words");
  const int step = std::max(1, total / options.max_descriptors);
  cv::BOWKMeansTrainer trainer(options.words,
                               cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS,
                                                options.iterations, 1e-3),
                               1, cv::KMEANS_PP_CENTERS);
  int k = 0;
  for (const cv::Mat& d : descriptors_per_image)
    for (int r = 0; r < d.rows; ++r, ++k)
      if (k % step == 0) trainer.add(AsFloat(d.row(r)));
  BowVocabulary v;
  v.descriptor_type_ = type;
  v.words_ = trainer.cluster();
  // Inverse document frequency over the training images.
  std::vector<int> documents(static_cast<std::size_t>(v.words_.rows), 0);
  int images = 0;
  for (const cv::Mat& d : descriptors_per_image) {
    if (d.empty()) continue;
    ++images;
    std::vector<bool> seen(documents.size(), false);
    for (int w : NearestWords(v.words_, d)) seen[static_cast<std::size_t>(w)] = true;
    for (std::size_t w = 0; w < seen.size(); ++w) documents[w] += seen[w] ? 1 : 0;
  }
  v.idf_ = cv::Mat(1, v.words_.rows, CV_32F);
  for (int w = 0; w < v.words_.rows; ++w)
    v.idf_.at<float>(0, w) = static_cast<float>(std::log(
        static_cast<double>(images) / std::max(1, documents[static_cast<std::size_t>(w)])));
  return v;
}

BowVocabulary BowVocabulary::Load(const std::string& path) {
  BowVocabulary v;
  int type = -1;
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError(path + ": cannot open the vocabulary");
    fs["words"] >> v.words_;
    fs["idf"] >> v.idf_;
    fs["descriptor_type"] >> type;
  } catch (const cv::Exception& e) {
    throw InputError(path + ": not a vocabulary file (" + e.err + ")");
  }
  v.descriptor_type_ = type;
  if (v.words_.empty() || v.words_.type() != CV_32F)
    throw InputError(path + ": words: missing or not a CV_32F matrix");
  if (v.idf_.type() != CV_32F || v.idf_.rows != 1 || v.idf_.cols != v.words_.rows)
    throw InputError(path + ": idf: must be 1 x " + std::to_string(v.words_.rows) + " CV_32F");
  if (type != CV_32F && type != CV_8U)
    throw InputError(path + ": descriptor_type: must be " + std::to_string(CV_32F) + " or " +
                     std::to_string(CV_8U));
  return v;
}

void BowVocabulary::Save(const std::string& path) const {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write the vocabulary (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw InputError(path + ": cannot write the vocabulary");
  fs << "words" << words_ << "idf" << idf_ << "descriptor_type" << descriptor_type_;
}

cv::Mat BowVocabulary::Describe(const cv::Mat& descriptors) const {
  cv::Mat v(1, words_.rows, CV_32F, cv::Scalar(0));
  if (descriptors.empty()) return v;
  if (descriptors.type() != descriptor_type_ || descriptors.cols != words_.cols)
    throw InputError("bag of words: the descriptors do not match the vocabulary's (" +
                     std::to_string(descriptors.cols) + " columns of type " +
                     std::to_string(descriptors.type()) + ")");
  // Term frequencies (BOWImgDescriptorExtractor's normalised histogram), then tf-idf.
  cv::BOWImgDescriptorExtractor extractor(cv::makePtr<cv::BFMatcher>(cv::NORM_L2));
  extractor.setVocabulary(words_);
  cv::Mat tf;
  extractor.compute(AsFloat(descriptors), tf);
  cv::multiply(tf, idf_, v);
  const double norm = cv::norm(v);
  if (norm > 0.0) v /= norm;
  return v;
}

double BowVocabulary::Score(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size() != b.size()) return 0.0;
  return std::max(0.0, a.dot(b));
}

}  // namespace cairn
