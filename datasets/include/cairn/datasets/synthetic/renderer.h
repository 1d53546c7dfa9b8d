#pragma once
// Rendering a synthetic scene from a pinhole camera: everything a sensor model needs.
//
// Method: every primitive whose bounding sphere meets the view frustum is tessellated (box: 12
// triangles; cylinder: `cylinder_segments` side quads + two fans), transformed into the camera
// frame, back-face culled, clipped against the near plane z = near and rasterised with a z-buffer
// at the pixel centres (OpenCV convention: pixel (u, v) is centred at integer coordinates). Inverse
// depth is affine in the image for a planar triangle, 1/z = (n . ((u - cx)/fx, (v - cy)/fy, 1)) / d
// for the plane n . p = d, which makes the interpolation perspective-correct; the visible surface
// point is then recomputed in double precision by intersecting the pixel ray with the triangle's
// plane, so depth, range and the face coordinates of the procedural textures are exact (deferred
// shading: texture and lighting are evaluated once per pixel, in face coordinates on the surface,
// not in the image). Lighting: colour = albedo * (ambient + (1 - ambient) * max(0, -n . l)),
// sRGB-encoded. Output is a pure function of the inputs (bitwise identical for identical inputs).

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cairn/datasets/synthetic/scene.h"
#include "cairn/frontend/camera.h"

namespace cairn::synthetic {

struct RenderedView {
  cv::Mat depth;          // CV_32FC1, z along the optical axis, metres; 0 = nothing hit
  cv::Mat range;          // CV_32FC1, Euclidean distance camera centre -> surface, metres
  cv::Mat albedo;         // CV_32FC3, linear RGB in [0, 1] (texture applied, no lighting)
  cv::Mat normal_camera;  // CV_32FC3, unit surface normal in the camera frame (facing the camera)
  cv::Mat object_ids;     // CV_32SC1, 0 = nothing
  cv::Mat face_ids;       // CV_32SC1, 0 = nothing
  cv::Mat color;          // CV_8UC3 BGR, albedo lit by the scene light + ambient, sRGB-encoded
};

struct RenderOptions {
  double near = 0.05;  // metres: the near clipping plane
  int cylinder_segments = 48;
  int debris_cylinder_segments = 16;  // small rods of debris (role "debris", <= 6 cm across)
  // Skip outputs a caller does not need, left empty (e.g. a shadow-map pass needs depth only).
  bool shade = true;          // albedo, normal_camera and color
  bool range_and_ids = true;  // range, object_ids and face_ids
};

// Renders the scene seen by `camera` at T_world_camera (z-buffer rasterisation, one sample per
// pixel centre, no distortion). Throws InputError for an invalid camera.
RenderedView RenderView(const Scene& scene, const PinholeCamera& camera,
                        const Pose3& T_world_camera);
RenderedView RenderView(const Scene& scene, const PinholeCamera& camera,
                        const Pose3& T_world_camera, const RenderOptions& options);

// The procedural texture of face `face` of `primitive` at face coordinates (s, t) in metres,
// linear RGB albedo in [0, 1]. Face coordinates (primitive frame): box faces +-x -> (y, z),
// +-y -> (x, z), +-z -> (x, y); cylinder side -> (radius * atan2(y, x), z), caps -> (x, y).
// The texture seed picks one of: value noise (4 octaves, 1.5-4.5 cm down to 2-5 mm cells), checker
// (1.5-5.5 cm squares) or speckle (dots of 2-6 mm on coarse noise), each mixing the face colour
// with a contrasting second colour, plus a fine grain (3 mm) everywhere so that SIFT finds
// keypoints.
// At full texture contrast (Scene::texture_contrast 1).
Eigen::Vector3f FaceAlbedo(const Primitive& primitive, int face, double s, double t);

// Linear [0, 1] -> 8-bit sRGB.
std::uint8_t LinearToSrgb8(float linear);

}  // namespace cairn::synthetic
