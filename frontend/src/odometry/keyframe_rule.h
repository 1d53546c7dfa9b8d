#pragma once
// Seed 001's keyframe rule: a frame registered to the keyframe becomes the next keyframe when its
// matches (RANSAC's inliers) fall below keyframe_min_matches; a frame the keyframe could not
// register always becomes one (it is registered to the previous frame or by the fallback).
// Internal.
#include "cairn/frontend/registration.h"

namespace cairn::internal {

bool NeedsNewKeyframe(const RegistrationResult& to_keyframe, int keyframe_min_matches);

}  // namespace cairn::internal
