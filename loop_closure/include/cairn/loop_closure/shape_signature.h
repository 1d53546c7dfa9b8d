#pragma once
// The shape signature of a landmark face (seed 003 Sect. 2.3): its boundary, seen down the face's
// normal (the fronto-parallel view), decomposed into straight segments; the histogram of segment
// orientations weighted by segment length. Two histograms are aligned by circular
// cross-correlation (the in-plane rotation between the faces), and the RMS difference at that
// alignment, normalised by the histograms' energy, is the shape disparity.
#include <vector>

#include <Eigen/Core>

namespace cairn {

/// Orientation histogram of a polygon's edges over [0, pi) (an edge and its reverse are one line):
/// bin k covers [k, k + 1) * pi / bins, each edge adds its length in metres (or the polygon's
/// unit), split linearly between the two bins nearest its orientation.
struct ShapeHistogram {
  std::vector<double> bins;

  double BinWidthRad() const;
  double Energy() const;  // sum of squared bins
};

/// The histogram of a closed polygon's edges (vertex i to i + 1, the last to the first).
/// `include_edge[i]`, when given (same size as the polygon), says whether edge i counts: the
/// caller leaves out edges that are not the face's own (the image border). bins >= 4.
ShapeHistogram EdgeOrientationHistogram(const std::vector<Eigen::Vector2d>& polygon, int bins,
                                        const std::vector<bool>* include_edge = nullptr);

struct ShapeAlignment {
  // The rotation of b against a in (-pi/2, pi/2]: b's histogram shifted by it matches a's best,
  // refined between bins by a parabola through the correlation's peak. A shape with a symmetry
  // of order k has k equally good answers modulo pi.
  double rotation_rad = 0.0;
  int shift_bins = 0;  // the best whole-bin shift: b's bin (i + shift) goes with a's bin i
  // || a - shift(b) || / sqrt(||a||^2 + ||b||^2) on the histograms smoothed by a Gaussian of one
  // bin, b interpolated at the fractional shift, the mean of both directions: in [0, 1] for
  // non-negative histograms, 0 for identical shapes, 1 when one is empty.
  double disparity = 1.0;
};

/// Aligns two histograms of the same number of bins (throws InputError otherwise).
/// Symmetric: Compare(b, a) has the same disparity and the opposite rotation.
ShapeAlignment CompareShapes(const ShapeHistogram& a, const ShapeHistogram& b);

}  // namespace cairn
