// ProjectorCalibration: validity, the default rig, and the "projector" JSON block.
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cairn/frontend/structured_light.h"
#include "cairn/graph/error.h"

namespace cairn {

bool ProjectorCalibration::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  std::string why;
  if (!camera.IsValid(&why)) return fail("camera: " + why);
  if (!projector.IsValid(&why)) return fail("projector: " + why);
  if (projector.HasDistortion())
    return fail(
        "projector.distortion: must be zero (a projector column is a plane only without it)");
  if (periods.empty()) return fail("periods: at least one fringe period is needed");
  for (std::size_t i = 0; i < periods.size(); ++i) {
    if (!std::isfinite(periods[i]) || !(periods[i] > 0.0))
      return fail("periods[" + std::to_string(i) +
                  "]: must be a positive number of projector pixels");
    if (i > 0 && !(periods[i] < periods[i - 1]))
      return fail("periods[" + std::to_string(i) +
                  "]: periods must decrease strictly (coarse to fine)");
  }
  if (periods.size() > 1 && periods[0] < projector.width)
    return fail("periods[0]: the coarsest period (" + std::to_string(periods[0]) +
                ") must cover the projector width (" + std::to_string(projector.width) + ")");
  const Eigen::Vector4d q = T_camera_projector.rotation.coeffs();
  const Eigen::Vector3d& t = T_camera_projector.translation;
  if (!q.allFinite() || !t.allFinite()) return fail("T_camera_projector: must be finite");
  if (std::abs(q.norm() - 1.0) > 1e-6) return fail("T_camera_projector: quaternion must be unit");
  if (t.norm() < 1e-6)
    return fail("T_camera_projector: no baseline (projector centre at the camera centre)");
  return true;
}

// The default rig. Camera: 640x480, f = 600 px (56 x 44 deg field of view), principal point at the
// image centre. Projector (DLP, 1024x768): f = 900 px (59 x 46 deg), centred principal point.
// Baseline 0.20 m along the camera's +x (projector to the camera's right, level with it), toed in
// by atan(0.20 / 1.05) = 10.8 deg about the camera's y axis so the two optical axes cross at z
// = 1.05 m, the middle of seed 000's 0.7-1.4 m working range: a fronto-parallel wall is lit over 85
// % or more of the camera image at 0.7 m and 95 % or more at 1.05-1.4 m. Triangulation sensitivity
// dz/du_p ~ z^2 / (b f_p): 2.7 mm per projector pixel at 0.7 m, 5.6 mm at 1 m, 11 mm at 1.4 m.
// Periods {1200, 343, 98, 28, 8} (15 images): the 1200 px period covers the 1024 px width with a
// 176 px guard band for the wrap point, and ratios of 3.5 keep the fringe-order decision (an error
// must reach pi) 3 sigma away even at a modulation of 3 grey levels (phase noise 0.28 rad), which
// dark rubble faces need; the 8 px fine period (5 camera pixels at 1 m) gives 0.07 mm per 0.01 rad
// of phase noise at 1 m.
ProjectorCalibration DefaultStructuredLightRig() {
  ProjectorCalibration c;
  c.camera.width = 640;
  c.camera.height = 480;
  c.camera.fx = c.camera.fy = 600.0;
  c.camera.cx = 319.5;
  c.camera.cy = 239.5;
  c.camera.distortion = {};
  c.projector.width = 1024;
  c.projector.height = 768;
  c.projector.fx = c.projector.fy = 900.0;
  c.projector.cx = 511.5;
  c.projector.cy = 383.5;
  c.projector.distortion = {};
  const double baseline = 0.20, convergence = 1.05;
  // Rotation about y by -atan(b / z0): the projector's z axis points to (-b, 0, z0) / |.|.
  const double angle = -std::atan2(baseline, convergence);
  c.T_camera_projector =
      Pose3::FromRotationVector(Eigen::Vector3d(0, angle, 0), Eigen::Vector3d(baseline, 0, 0));
  c.periods = {1200.0, 343.0, 98.0, 28.0, 8.0};
  return c;
}

namespace {

using nlohmann::json;

nlohmann::ordered_json CameraJson(const PinholeCamera& c) {
  nlohmann::ordered_json j;
  j["width"] = c.width;
  j["height"] = c.height;
  j["fx"] = c.fx;
  j["fy"] = c.fy;
  j["cx"] = c.cx;
  j["cy"] = c.cy;
  j["distortion"] = std::vector<double>(c.distortion.begin(), c.distortion.end());
  return j;
}

struct Reader {
  std::string name;
  [[noreturn]] void Fail(const std::string& field, const std::string& why) const {
    throw InputError(name + ": " + field + ": " + why);
  }
  const json& Get(const json& j, const std::string& key, const std::string& field) const {
    if (!j.is_object()) Fail(field, "expected an object");
    auto it = j.find(key);
    if (it == j.end()) Fail(field + "." + key, "missing");
    return *it;
  }
  double Number(const json& j, const std::string& field) const {
    if (!j.is_number()) Fail(field, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(field, "must be finite");
    return v;
  }
  int Integer(const json& j, const std::string& field) const {
    if (!j.is_number_integer()) Fail(field, "expected an integer");
    return j.get<int>();
  }
  std::vector<double> Array(const json& j, const std::string& field, std::size_t n) const {
    if (!j.is_array()) Fail(field, "expected an array");
    if (n != 0 && j.size() != n)
      Fail(field, "expected " + std::to_string(n) + " numbers, got " + std::to_string(j.size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < j.size(); ++i)
      v.push_back(Number(j[i], field + "[" + std::to_string(i) + "]"));
    return v;
  }
  PinholeCamera Camera(const json& j, const std::string& field) const {
    PinholeCamera c;
    c.width = Integer(Get(j, "width", field), field + ".width");
    c.height = Integer(Get(j, "height", field), field + ".height");
    c.fx = Number(Get(j, "fx", field), field + ".fx");
    c.fy = Number(Get(j, "fy", field), field + ".fy");
    c.cx = Number(Get(j, "cx", field), field + ".cx");
    c.cy = Number(Get(j, "cy", field), field + ".cy");
    if (j.contains("distortion")) {
      const auto d = Array(j["distortion"], field + ".distortion", 0);
      if (d.size() > 5) Fail(field + ".distortion", "at most 5 coefficients (k1, k2, p1, p2, k3)");
      for (std::size_t i = 0; i < d.size(); ++i) c.distortion[i] = d[i];
    }
    std::string why;
    if (!c.IsValid(&why)) Fail(field, why);
    return c;
  }
};

}  // namespace

std::string ProjectorCalibrationToJson(const ProjectorCalibration& c) {
  nlohmann::ordered_json j;
  j["camera"] = CameraJson(c.camera);
  j["projector"] = CameraJson(c.projector);
  const auto& q = c.T_camera_projector.rotation;
  const auto& t = c.T_camera_projector.translation;
  j["T_camera_projector"]["translation"] = {t.x(), t.y(), t.z()};
  j["T_camera_projector"]["quaternion_xyzw"] = {q.x(), q.y(), q.z(), q.w()};
  j["periods"] = c.periods;
  return j.dump(2);
}

ProjectorCalibration ProjectorCalibrationFromJson(const std::string& text,
                                                  const std::string& name) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(name + ": not valid JSON (" + e.what() + ")");
  }
  Reader r{name};
  if (!doc.is_object()) r.Fail("(top level)", "expected a JSON object");
  std::string prefix;
  const json* block = &doc;
  if (doc.contains("projector") && doc["projector"].is_object() &&
      doc["projector"].contains("projector")) {
    block = &doc["projector"];
    prefix = "projector.";
  } else if (!doc.contains("camera") || !doc.contains("T_camera_projector")) {
    r.Fail("projector", "missing (no structured-light calibration block)");
  }
  const json& b = *block;
  ProjectorCalibration c;
  c.camera = r.Camera(r.Get(b, "camera", prefix + "camera"), prefix + "camera");
  c.projector = r.Camera(r.Get(b, "projector", prefix + "projector"), prefix + "projector");
  const std::string pose_field = prefix + "T_camera_projector";
  const json& pose = r.Get(b, "T_camera_projector", pose_field);
  const auto t = r.Array(r.Get(pose, "translation", pose_field), pose_field + ".translation", 3);
  const auto q =
      r.Array(r.Get(pose, "quaternion_xyzw", pose_field), pose_field + ".quaternion_xyzw", 4);
  Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (quat.norm() < 1e-9) r.Fail(pose_field + ".quaternion_xyzw", "must not be zero");
  quat.normalize();
  c.T_camera_projector = Pose3(quat, Eigen::Vector3d(t[0], t[1], t[2]));
  c.periods = r.Array(r.Get(b, "periods", prefix + "periods"), prefix + "periods", 0);
  std::string why;
  if (!c.IsValid(&why)) throw InputError(name + ": " + prefix + why);
  return c;
}

ProjectorCalibration ReadProjectorCalibration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the calibration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ProjectorCalibrationFromJson(ss.str(), path);
}

}  // namespace cairn
