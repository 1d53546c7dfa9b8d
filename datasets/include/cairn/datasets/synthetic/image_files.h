#pragma once
// Fast lossless PNG and TIFF files for synthetic sequences (sequence.h). Standard files, read by
// cv::imread, libpng and libtiff like any other; only the encoder is ours, because it is where a
// structured-light frame spent half of its time: libpng tries all five PNG row filters on every row
// (OpenCV offers no way to pick one) and zlib searches for string matches that noisy, textured
// images hardly have. Here each image gets one fixed filter, and the deflate stream has dynamic
// Huffman codes per block with run-length matches only (distance 1, like zlib's Z_RLE strategy):
// 5-10x faster than cv::imwrite at level 1, files within a few per cent of its size for the
// fringe, colour and depth images, and far smaller for the id and depth TIFFs, which cv::imwrite
// stores uncompressed for 32-bit samples.
//
// PNG: CV_8UC1 (grey), CV_8UC3 (BGR in memory, RGB in the file, as cv::imwrite), CV_16UC1.
// TIFF: single-channel CV_8U, CV_16U, CV_32S, CV_32F; little-endian, one strip,
//   Adobe deflate compression with the horizontal predictor (integers) or the floating-point
//   predictor (floats, TIFF Technical Note 3).

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cairn::synthetic {

enum class PngFilter { kNone = 0, kSub = 1, kUp = 2, kAverage = 3, kPaeth = 4 };

// What the filtered rows of a PNG look like: kNoisy (textured, noisy images: literals only, the
// search for runs would cost time for nothing) or kFlat (masks and other images with long runs of
// equal bytes: runs become matches, 5x smaller files).
enum class PngContent { kNoisy, kFlat };

// The file bytes. Throws InputError for an unsupported image type.
std::vector<std::uint8_t> EncodePng(const cv::Mat& image, PngFilter filter,
                                    PngContent content = PngContent::kNoisy);
std::vector<std::uint8_t> EncodeTiff(const cv::Mat& image);

// Encode and write; InputError naming the path if the type is unsupported or the file can't be
// written.
void WritePng(const std::string& path, const cv::Mat& image, PngFilter filter,
              PngContent content = PngContent::kNoisy);
void WriteTiff(const std::string& path, const cv::Mat& image);

}  // namespace cairn::synthetic
