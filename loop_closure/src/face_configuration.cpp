#include "cairn/loop_closure/face_configuration.h"

#include <algorithm>
#include <cmath>

#include <igraph/igraph.h>
#include <Eigen/Geometry>

#include "cairn/graph/error.h"

namespace cairn {

namespace {

constexpr double kPi = 3.14159265358979323846;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi;
}

// The largest cliques of an undirected graph on n vertices (igraph); the first of them, or an
// empty set when there is no vertex.
std::vector<int> MaximumClique(int n, const std::vector<std::pair<int, int>>& edges) {
  if (n == 0) return {};
  igraph_vector_int_t edge_list;
  if (igraph_vector_int_init(&edge_list, static_cast<igraph_integer_t>(2 * edges.size())) !=
      IGRAPH_SUCCESS)
    throw std::bad_alloc();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    VECTOR(edge_list)[2 * i] = edges[i].first;
    VECTOR(edge_list)[2 * i + 1] = edges[i].second;
  }
  igraph_t graph;
  igraph_vector_int_list_t cliques;
  std::vector<int> best;
  const bool created = igraph_create(&graph, &edge_list, n, IGRAPH_UNDIRECTED) == IGRAPH_SUCCESS;
  igraph_vector_int_destroy(&edge_list);
  if (!created) throw std::bad_alloc();
  if (igraph_vector_int_list_init(&cliques, 0) != IGRAPH_SUCCESS) {
    igraph_destroy(&graph);
    throw std::bad_alloc();
  }
  const bool found = igraph_largest_cliques(&graph, &cliques) == IGRAPH_SUCCESS;
  if (found && igraph_vector_int_list_size(&cliques) > 0) {
    const igraph_vector_int_t* first = igraph_vector_int_list_get_ptr(&cliques, 0);
    for (igraph_integer_t i = 0; i < igraph_vector_int_size(first); ++i)
      best.push_back(static_cast<int>(VECTOR(*first)[i]));
  }
  igraph_vector_int_list_destroy(&cliques);
  igraph_destroy(&graph);
  if (!found) throw std::bad_alloc();
  std::sort(best.begin(), best.end());
  return best;
}

// The in-plane direction of the query face that corresponds to the place face's u axis.
Eigen::Vector3d QueryDirection(const LandmarkFace& query, double rotation_rad) {
  return std::cos(rotation_rad) * query.u_axis_camera +
         std::sin(rotation_rad) * query.v_axis_camera;
}

}  // namespace

bool ConsistentPair(const LandmarkFace& query_a, const LandmarkFace& place_a,
                    const LandmarkFace& query_b, const LandmarkFace& place_b,
                    const FaceConfigurationOptions& o) {
  const Eigen::Vector3d dq = query_b.centroid_camera - query_a.centroid_camera;
  const Eigen::Vector3d dp = place_b.centroid_camera - place_a.centroid_camera;
  const double lq = dq.norm(), lp = dp.norm();
  if (std::abs(lq - lp) > o.distance_tolerance_m + o.distance_tolerance_relative * std::max(lq, lp))
    return false;
  const double normals_q = AngleDeg(query_a.normal_camera, query_b.normal_camera);
  const double normals_p = AngleDeg(place_a.normal_camera, place_b.normal_camera);
  if (std::abs(normals_q - normals_p) > o.normal_angle_tolerance_deg) return false;
  if (std::min(lq, lp) >= o.min_baseline_m) {
    if (std::abs(AngleDeg(query_a.normal_camera, dq) - AngleDeg(place_a.normal_camera, dp)) >
            o.baseline_angle_tolerance_deg ||
        std::abs(AngleDeg(query_b.normal_camera, dq) - AngleDeg(place_b.normal_camera, dp)) >
            o.baseline_angle_tolerance_deg)
      return false;
  }
  return true;
}

FaceConfiguration ReasonAboutConfiguration(const Place& query, const Place& place,
                                           const std::vector<FaceCorrespondence>& correspondences,
                                           const FaceConfigurationOptions& options) {
  for (const FaceCorrespondence& c : correspondences)
    if (c.query_face < 0 || c.place_face < 0 ||
        static_cast<std::size_t>(c.query_face) >= query.faces.size() ||
        static_cast<std::size_t>(c.place_face) >= place.faces.size())
      throw InputError("face configuration: a correspondence names a face the place lacks");
  const int n = static_cast<int>(correspondences.size());
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const FaceCorrespondence& a = correspondences[static_cast<std::size_t>(i)];
      const FaceCorrespondence& b = correspondences[static_cast<std::size_t>(j)];
      if (a.query_face == b.query_face || a.place_face == b.place_face) continue;
      if (ConsistentPair(query.faces[static_cast<std::size_t>(a.query_face)],
                         place.faces[static_cast<std::size_t>(a.place_face)],
                         query.faces[static_cast<std::size_t>(b.query_face)],
                         place.faces[static_cast<std::size_t>(b.place_face)], options))
        edges.emplace_back(i, j);
    }
  FaceConfiguration out;
  std::vector<int> clique = MaximumClique(n, edges);
  // A single vertex: the most distinctive correspondence.
  if (clique.size() == 1 && n > 0) {
    int best = 0;
    for (int i = 1; i < n; ++i)
      if (correspondences[static_cast<std::size_t>(i)].match.combined <
          correspondences[static_cast<std::size_t>(best)].match.combined)
        best = i;
    clique = {best};
  }
  for (int i : clique) out.consistent.push_back(correspondences[static_cast<std::size_t>(i)]);

  const bool enough = static_cast<int>(out.consistent.size()) >= options.min_consistent_faces;
  const bool distinctive_single =
      out.consistent.size() == 1 &&
      out.consistent.front().match.combined <= options.single_face_max_combined;
  if (!enough && !distinctive_single) return out;

  // Umeyama over each face's centroid and a point 0.25 m along its normal (and, for a single
  // face, one along its in-plane direction).
  const std::size_t per_face = out.consistent.size() == 1 ? 3 : 2;
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(per_face * out.consistent.size()));
  Eigen::Matrix3Xd to(3, from.cols());
  Eigen::Index col = 0;
  for (const FaceCorrespondence& c : out.consistent) {
    const LandmarkFace& q = query.faces[static_cast<std::size_t>(c.query_face)];
    const LandmarkFace& p = place.faces[static_cast<std::size_t>(c.place_face)];
    from.col(col) = q.centroid_camera;
    to.col(col++) = p.centroid_camera;
    from.col(col) = q.centroid_camera + 0.25 * q.normal_camera;
    to.col(col++) = p.centroid_camera + 0.25 * p.normal_camera;
    if (per_face == 3) {
      from.col(col) = q.centroid_camera + 0.25 * QueryDirection(q, c.match.rotation_rad);
      to.col(col++) = p.centroid_camera + 0.25 * p.u_axis_camera;
    }
  }
  const Eigen::Matrix4d T = Eigen::umeyama(from, to, false);
  Pose3 pose;
  pose.rotation = Eigen::Quaterniond(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).normalized();
  pose.translation = T.topRightCorner<3, 1>();
  out.T_place_query = pose;
  out.single_face = per_face == 3;
  return out;
}

}  // namespace cairn
