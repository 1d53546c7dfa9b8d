#include "keyframe_rule.h"

namespace cairn::internal {

bool NeedsNewKeyframe(const RegistrationResult& to_keyframe, int keyframe_min_matches) {
  return !to_keyframe.converged() || to_keyframe.inliers < keyframe_min_matches;
}

}  // namespace cairn::internal
