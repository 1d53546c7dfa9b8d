#pragma once
// Internals shared by the structured-light sources (not installed).
#include "cairn/frontend/structured_light.h"

namespace cairn::internal {

// Depth of camera pixel (u, v) from the absolute phase of the finest period; false if the column
// is outside the projector or the depth outside the decode range.
bool DepthFromAbsolutePhase(const FringeDecoder& decoder, int u, int v, double abs_phase,
                            double* depth);

// The single-period fallback: quality-guided spatial unwrapping of out->wrapped_phase over the
// `candidate` pixels (255 = passed the photometric tests), quality = out->modulation, then the
// fringe order of each connected region chosen by the depth range. Fills unwrapped_phase, depth,
// valid.
void SpatialUnwrapAndTriangulate(const FringeDecoder& decoder, const cv::Mat& candidate,
                                 DecodedFringes* out);

}  // namespace cairn::internal
