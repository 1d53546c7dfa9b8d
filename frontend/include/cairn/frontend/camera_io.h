#pragma once
// camera.json: a camera's intrinsics plus the sensor that produced a sequence.
//
//   {
//     "camera": {"width": 640, "height": 480, "fx": 517.3, "fy": 516.5, "cx": 318.6, "cy": 255.3,
//                "distortion": [k1, k2, p1, p2, k3]},
//     "depth_scale": 5000,
//     "sensor": {"model": "kinect", "<parameter>": <number or string>, ...}
//   }
//
// "camera" is required; inside it width, height, fx, fy, cx, cy are required and "distortion"
// (OpenCV order, 5 numbers) is optional (default all zero). "depth_scale" (raw 16-bit depth units
// per metre, > 0) and "sensor" are optional. Any other top-level key (e.g. a "projector" block
// written by the structured-light code) is accepted and ignored by this reader.
// Errors are InputError naming the file and the field ("camera.json: camera.fx must be positive").

#include <map>
#include <string>

#include "cairn/frontend/camera.h"

namespace cairn {

struct SensorDescription {
  std::string model = "none";   // "none", "kinect", "tof", "structured-light", ...
  double depth_scale = 5000.0;  // raw depth units per metre (TUM: 5000)
  // Numeric sensor parameters ("sensor": {"noise_sigma": 0.001} -> parameters["noise_sigma"]).
  std::map<std::string, double> parameters;
  // String-valued sensor parameters other than "model".
  std::map<std::string, std::string> text;
};

// Parses camera.json text; `name` (the file) is used in error messages. `sensor` (optional)
// receives depth_scale and the "sensor" block.
PinholeCamera ParseCameraJson(const std::string& text, const std::string& name,
                              SensorDescription* sensor = nullptr);

// Reads and parses `path`. A missing / unreadable file is an InputError naming it.
PinholeCamera ReadCameraJson(const std::string& path, SensorDescription* sensor = nullptr);

// Writes camera + sensor as camera.json (the camera must be valid: InputError otherwise, and if
// the file cannot be written). Booleans/arrays/objects cannot be expressed in SensorDescription.
void WriteCameraJson(const std::string& path, const PinholeCamera& camera,
                     const SensorDescription& sensor = {});

}  // namespace cairn
