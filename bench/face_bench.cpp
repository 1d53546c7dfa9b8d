// Landmark faces on a TUM-layout sequence (seed 003 Sect. 2.2-2.3): what the segmentation finds on
// each sampled frame, and, on a `cairn synth` folder (which has the true face ids), how pure the
// faces are; and the seed's Tables 1-2 experiment between two visits of one place.
//
//   cairn_face_bench TUM_DIR [--every N] [--visits A,B] [--colour-space rgb|chroma]
//                    [--edge-threshold G] [--blur SIGMA] [--scale S] [--min-area F]
//                    [--colour-metric rgb|lab] [--matrices]
//
// Per sequence one JSON line: frames, regions, faces and the drop counts per frame, the time per
// frame (median, ms), and with truth the pixel-weighted purity (share of a face's pixels on its
// majority true face) and faces per true face. --visits A,B: the faces of frames A and B, their
// true partners (same majority true face, at least half of each face's pixels), and how often a
// face's true partner has the lowest combined disparity (colour + shape) among B's faces (rank 1),
// in one JSON line; --matrices prints the colour and shape disparity matrices as well.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include "cairn/frontend/tum_rgbd_source.h"
#include "cairn/loop_closure/colour.h"
#include "cairn/loop_closure/face_extraction.h"

namespace {

// The majority true face id of a face's region and its share of the region's pixels.
std::pair<int, double> MajorityFace(const cairn::FrameFaces& faces, int label,
                                    const cv::Mat& face_ids) {
  std::map<int, int> counts;
  int total = 0;
  for (int v = 0; v < faces.regions.labels.rows; ++v) {
    const int* row = faces.regions.labels.ptr<int>(v);
    const int* ids = face_ids.ptr<int>(v);
    for (int u = 0; u < faces.regions.labels.cols; ++u)
      if (row[u] == label) {
        ++counts[ids[u]];
        ++total;
      }
  }
  std::pair<int, int> best{0, 0};
  for (const auto& [id, n] : counts)
    if (n > best.second) best = {id, n};
  return {best.first, total ? static_cast<double>(best.second) / total : 0.0};
}

}  // namespace

namespace {

int Run(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: cairn_face_bench TUM_DIR [--every N] [--visits A,B] ...\n";
    return 2;
  }
  const std::string folder = argv[1];
  int every = 10, visit_a = -1, visit_b = -1;
  bool matrices = false;
  std::string dump;  // --dump FILE.png: the first sampled frame's faces over its image
  cairn::FaceExtractionOptions options;
  cairn::ColourMetric metric = cairn::ColourMetric::kLab;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--every")
      every = std::stoi(value());
    else if (a == "--visits") {
      const std::string v = value();
      const auto comma = v.find(',');
      visit_a = std::stoi(v.substr(0, comma));
      visit_b = std::stoi(v.substr(comma + 1));
    } else if (a == "--colour-space") {
      options.regions.colour_space = *cairn::RegionColourSpaceFromString(value());
    } else if (a == "--edge-threshold") {
      options.regions.edge_threshold = std::stod(value());
    } else if (a == "--blur") {
      options.regions.blur_sigma_px = std::stod(value());
    } else if (a == "--scale") {
      options.regions.working_scale = std::stod(value());
    } else if (a == "--min-area") {
      options.regions.min_area_fraction = std::stod(value());
    } else if (a == "--intensity-weight") {
      options.regions.intensity_weight = std::stod(value());
    } else if (a == "--colour-metric") {
      metric = *cairn::ColourMetricFromString(value());
    } else if (a == "--dump") {
      dump = value();
    } else if (a == "--matrices") {
      matrices = true;
    } else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  cairn::TumRgbdSource source(folder);
  std::vector<double> ms;
  double regions = 0, faces = 0, without_depth = 0, not_planar = 0, oblique = 0, small = 0;
  double purity_pixels = 0, pixels = 0;
  std::map<int, int> faces_per_true;
  int frames = 0;
  bool truth = false;
  for (std::size_t index = 0; index < source.Size(); index += static_cast<std::size_t>(every)) {
    cairn::FrameTruth frame_truth;
    const cairn::Frame frame = source.Load(index, &frame_truth);
    const auto t0 = std::chrono::steady_clock::now();
    const cairn::FrameFaces f = cairn::ExtractFaces(frame, nullptr, options);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (frames == 0 && !dump.empty()) {
      cv::Mat picture = frame.image.clone();
      for (const cairn::LandmarkFace& face : f.faces) {
        const cv::Scalar colour((face.region_label * 73) % 256, (face.region_label * 151) % 256,
                                (face.region_label * 199) % 256);
        picture.setTo(colour, f.regions.labels == face.region_label);
      }
      cv::imwrite(dump, picture);
    }
    ++frames;
    regions += f.report.regions;
    faces += f.report.faces;
    without_depth += f.report.without_depth;
    not_planar += f.report.not_planar;
    oblique += f.report.oblique;
    small += f.report.dropped_small;
    if (!frame_truth.face_ids.empty()) {
      truth = true;
      std::map<int, int> seen;
      for (const cairn::LandmarkFace& face : f.faces) {
        const auto [id, share] = MajorityFace(f, face.region_label, frame_truth.face_ids);
        purity_pixels += share * face.pixel_count;
        pixels += face.pixel_count;
        ++seen[id];
      }
      for (const auto& [id, n] : seen) faces_per_true[n]++;
    }
  }
  std::sort(ms.begin(), ms.end());
  nlohmann::json line;
  line["sequence"] = folder;
  line["frames"] = frames;
  line["colour_space"] = cairn::ToString(options.regions.colour_space);
  line["edge_threshold"] = options.regions.edge_threshold;
  line["regions_per_frame"] = regions / std::max(frames, 1);
  line["faces_per_frame"] = faces / std::max(frames, 1);
  line["dropped_small_per_frame"] = small / std::max(frames, 1);
  line["without_depth_per_frame"] = without_depth / std::max(frames, 1);
  line["not_planar_per_frame"] = not_planar / std::max(frames, 1);
  line["oblique_per_frame"] = oblique / std::max(frames, 1);
  line["ms_median"] = ms.empty() ? 0.0 : ms[ms.size() / 2];
  if (truth) {
    line["purity"] = pixels > 0 ? purity_pixels / pixels : 0.0;
    int single = 0, total = 0;
    for (const auto& [n, count] : faces_per_true) {
      total += count;
      if (n == 1) single += count;
    }
    line["true_faces_with_one_face"] = total ? static_cast<double>(single) / total : 0.0;
  }
  std::cout << line.dump() << "\n";

  if (visit_a >= 0 && visit_b >= 0) {
    cairn::FrameTruth truth_a, truth_b;
    const cairn::Frame frame_a = source.Load(static_cast<std::size_t>(visit_a), &truth_a);
    const cairn::Frame frame_b = source.Load(static_cast<std::size_t>(visit_b), &truth_b);
    const cairn::FrameFaces fa = cairn::ExtractFaces(frame_a, nullptr, options);
    const cairn::FrameFaces fb = cairn::ExtractFaces(frame_b, nullptr, options);
    std::vector<int> id_a, id_b;
    for (const auto& face : fa.faces) {
      const auto [id, share] = MajorityFace(fa, face.region_label, truth_a.face_ids);
      id_a.push_back(share >= 0.5 ? id : -1);
    }
    for (const auto& face : fb.faces) {
      const auto [id, share] = MajorityFace(fb, face.region_label, truth_b.face_ids);
      id_b.push_back(share >= 0.5 ? id : -2);
    }
    int with_partner = 0, rank1 = 0, rank1_colour = 0, rank1_shape = 0;
    for (std::size_t i = 0; i < fa.faces.size(); ++i) {
      std::vector<double> combined, colour, shape;
      int partner = -1;
      for (std::size_t j = 0; j < fb.faces.size(); ++j) {
        colour.push_back(
            cairn::ColourDisparity(fa.faces[i].mean_rgb, fb.faces[j].mean_rgb, metric));
        shape.push_back(cairn::CompareShapes(fa.faces[i].shape, fb.faces[j].shape).disparity);
        combined.push_back(0.5 * (colour.back() + shape.back()));
        if (id_a[i] > 0 && id_a[i] == id_b[j]) partner = static_cast<int>(j);
      }
      if (matrices) {
        std::printf("a%-3zu id %-6d", i, id_a[i]);
        for (std::size_t j = 0; j < fb.faces.size(); ++j)
          std::printf(" %s%.3f/%.3f", static_cast<int>(j) == partner ? "*" : " ", colour[j],
                      shape[j]);
        std::printf("\n");
      }
      if (partner < 0) continue;
      ++with_partner;
      auto lowest = [&](const std::vector<double>& v) {
        return static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin()) == partner;
      };
      rank1 += lowest(combined);
      rank1_colour += lowest(colour);
      rank1_shape += lowest(shape);
    }
    nlohmann::json visits;
    visits["visits"] = {visit_a, visit_b};
    visits["colour_metric"] = cairn::ToString(metric);
    visits["faces"] = {fa.faces.size(), fb.faces.size()};
    visits["with_true_partner"] = with_partner;
    visits["partner_lowest_combined"] = rank1;
    visits["partner_lowest_colour"] = rank1_colour;
    visits["partner_lowest_shape"] = rank1_shape;
    std::cout << visits.dump() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cairn_face_bench: " << e.what() << "\n";
    return 1;
  }
}
