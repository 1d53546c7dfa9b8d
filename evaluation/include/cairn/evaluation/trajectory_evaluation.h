#pragma once
// An estimated trajectory evaluated against ground truth, as `cairn eval ate` and `cairn eval rpe`
// write it: the JSON documents (metres, degrees where a key says _deg) and the RPE plot.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "cairn/evaluation/trajectory_metrics.h"

namespace cairn::evaluation {

// The two trajectory files an evaluation read, as the JSON documents name them.
struct EvaluatedFiles {
  std::string groundtruth_path;
  std::string estimate_path;
  std::size_t groundtruth_poses = 0;
  std::size_t estimate_poses = 0;
  std::string duplicate_stamps;  // the rule for repeated timestamps: last, first or error
};

// The ATE document: statistics, options and the alignment p_gt = R * (scale * p_est) + t.
nlohmann::json AteJson(const AteResult& ate, const AteOptions& options,
                       const EvaluatedFiles& files);
// The RPE document: translation (m) and rotation (deg) statistics, flat and nested, and options.
nlohmann::json RpeJson(const RpeResult& rpe, const RpeOptions& options,
                       const EvaluatedFiles& files);

// Writes `document` (2-space indent, a final newline); throws InputError naming the file.
void WriteJsonFile(const std::string& path, const nlohmann::json& document);

// The translational error of every pair over time (the first pose's stamp), with the RMSE and the
// mean, as a self-contained SVG at `path`; `description` goes into the subtitle (e.g.
// "est.txt vs gt.txt"). Throws InputError if the file cannot be written.
void WriteRpePlot(const RpeResult& rpe, const RpeOptions& options, const std::string& description,
                  const std::string& path);

// "all pairs", or "delta <delta %.3f> <unit>" for a fixed delta.
std::string RpePairingName(const RpeOptions& options);

}  // namespace cairn::evaluation
