#pragma once
// Sample records shared by the DDS tests and their helper process (no GoogleTest here), and the
// test domain id.

#include <unistd.h>

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/dds/records.h"

namespace cairn::dds::test {

// A domain of this process: 1..200 from the process id. ctest runs every test in its own process,
// so concurrent tests (and other people's test runs on this machine) rarely share a domain, and
// TopicName() below keeps them apart when they do. Domain 0 (ROS 2's default) is never used.
inline std::uint32_t TestDomain() { return 1 + static_cast<std::uint32_t>(getpid()) % 200; }

inline Pose3 SomePose(double seed) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3 + seed, -0.5, 0.8).normalized();
  return Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(0.4 + 0.1 * seed, axis)),
               Eigen::Vector3d(1.25 + seed, -2.5, 0.125 * seed));
}

// A symmetric positive-definite information matrix with distinct entries (off-diagonal terms
// included, so that row/column order mistakes show).
inline ConstraintRecord::Information SomeInformation() {
  ConstraintRecord::Information a;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) = 0.1 * (i + 1) + 0.01 * (j + 1) * (i % 2 ? -1 : 1);
  return a * a.transpose() + 10.0 * ConstraintRecord::Information::Identity();
}

inline ConstraintRecord SomeConstraint() {
  ConstraintRecord r;
  r.stamp = 1700000123.456789;
  r.producer = 9;
  r.from = {7, 41};
  r.to = {8, 99};
  r.kind = ConstraintKind::kLoop;
  r.T_from_to = SomePose(1.0);
  r.information = SomeInformation();
  r.sequence = 123456789012345ll;
  r.fallback = true;
  return r;
}

// A frame with deterministic, position-dependent bytes (so that shifted or truncated data shows).
inline RgbdFrameRecord SomeRgbdFrame(std::uint32_t width, std::uint32_t height) {
  RgbdFrameRecord r;
  r.header = Header{Stamp{5, 6}, "camera_optical"};
  r.robot = 2;
  r.sequence = 77;
  r.width = width;
  r.height = height;
  r.colour_encoding = "bgr8";
  r.depth_encoding = "16UC1";
  r.colour.resize(std::size_t{width} * height * 3);
  r.depth.resize(std::size_t{width} * height * 2);
  for (std::size_t i = 0; i < r.colour.size(); ++i)
    r.colour[i] = static_cast<std::uint8_t>((i * 31 + 7) % 251);
  for (std::size_t i = 0; i < r.depth.size(); ++i)
    r.depth[i] = static_cast<std::uint8_t>((i * 17 + 3) % 253);
  r.depth_scale = 5000.0;
  r.fx = 525.0;
  r.fy = 526.5;
  r.cx = 319.5;
  r.cy = 239.25;
  return r;
}

}  // namespace cairn::dds::test
