#pragma once
// A frame rendered by the simulator: what the sensor gives, and beside it what only the simulator
// knows (the true pose, the noise-free depth, the object and face under every pixel).

#include "cairn/frontend/frame.h"
#include "cairn/frontend/frame_truth.h"

namespace cairn::synthetic {

struct SimulatedFrame {
  Frame frame;
  FrameTruth truth;
};

}  // namespace cairn::synthetic
