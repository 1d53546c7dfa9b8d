#include "cairn/loop_closure/place_database.h"

#include <algorithm>
#include <map>
#include <set>

// nanoflann 1.4's dynamic index leaves a bounding box it fills later uninitialised at construction.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

#include "cairn/graph/error.h"

namespace cairn {

namespace {

// nanoflann's dataset adaptor over the faces' signatures.
struct SignatureCloud {
  std::vector<std::array<float, kFaceSignatureSize>> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // let nanoflann compute it
  }
};

using SignatureTree =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<float, SignatureCloud>,
                                               SignatureCloud, kFaceSignatureSize, std::size_t>;

}  // namespace

struct PlaceDatabase::Impl {
  std::vector<Place> places;
  SignatureCloud cloud;
  // Which place and face each signature belongs to.
  std::vector<std::pair<std::size_t, int>> owner;
  std::unique_ptr<SignatureTree> tree;

  Impl()
      : tree(std::make_unique<SignatureTree>(kFaceSignatureSize, cloud,
                                             nanoflann::KDTreeSingleIndexAdaptorParams(10))) {}
};

bool ExcludedAsRecent(const Place& query, const Place& place, const PlaceSearchOptions& options) {
  if (place.robot != query.robot) return false;
  return query.keyframe_id - place.keyframe_id <= options.exclude_recent_keyframes ||
         query.path_length_m - place.path_length_m < options.exclude_recent_path_m ||
         place.keyframe_id >= query.keyframe_id;
}

PlaceDatabase::PlaceDatabase() : impl_(std::make_unique<Impl>()) {}
PlaceDatabase::~PlaceDatabase() = default;
PlaceDatabase::PlaceDatabase(PlaceDatabase&&) noexcept = default;
PlaceDatabase& PlaceDatabase::operator=(PlaceDatabase&&) noexcept = default;

std::size_t PlaceDatabase::Add(Place place) {
  const std::size_t index = impl_->places.size();
  for (LandmarkFace& face : place.faces) face.keyframe_id = place.keyframe_id;
  const std::size_t first = impl_->cloud.points.size();
  for (std::size_t f = 0; f < place.faces.size(); ++f) {
    impl_->cloud.points.push_back(FaceSignature(place.faces[f]));
    impl_->owner.emplace_back(index, static_cast<int>(f));
  }
  impl_->places.push_back(std::move(place));
  if (impl_->cloud.points.size() > first)
    impl_->tree->addPoints(first, impl_->cloud.points.size() - 1);
  return index;
}

std::size_t PlaceDatabase::size() const { return impl_->places.size(); }

const Place& PlaceDatabase::at(std::size_t index) const {
  if (index >= impl_->places.size()) throw InputError("PlaceDatabase::at: no such place");
  return impl_->places[index];
}

std::size_t PlaceDatabase::FaceCount() const { return impl_->cloud.points.size(); }

std::vector<PlaceCandidate> PlaceDatabase::Candidates(const Place& query,
                                                      const PlaceSearchOptions& options) const {
  if (options.neighbours_per_face < 1) throw InputError("place search: neighbours_per_face >= 1");
  std::vector<PlaceCandidate> candidates;
  if (impl_->cloud.points.empty()) return candidates;
  auto excluded = [&](const Place& p) { return ExcludedAsRecent(query, p, options); };
  std::map<std::size_t, PlaceCandidate> by_place;
  std::map<std::size_t, std::set<int>> matched_faces;
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(options.neighbours_per_face),
                                              impl_->cloud.points.size());
  std::vector<std::size_t> indices(k);
  std::vector<float> distances(k);
  for (std::size_t qf = 0; qf < query.faces.size(); ++qf) {
    const auto signature = FaceSignature(query.faces[qf]);
    nanoflann::KNNResultSet<float, std::size_t> result(k);
    result.init(indices.data(), distances.data());
    impl_->tree->findNeighbors(result, signature.data(), nanoflann::SearchParams());
    for (std::size_t i = 0; i < result.size(); ++i) {
      const auto [place_index, face_index] = impl_->owner[indices[i]];
      const Place& place = impl_->places[place_index];
      if (excluded(place)) continue;
      const FaceMatch match = CompareFaces(place.faces[static_cast<std::size_t>(face_index)],
                                           query.faces[qf], options.face);
      if (!match.accepted) continue;
      PlaceCandidate& c = by_place[place_index];
      c.place = place_index;
      c.votes += 1.0 - match.combined;
      c.correspondences.push_back({static_cast<int>(qf), face_index, match});
      matched_faces[place_index].insert(static_cast<int>(qf));
    }
  }
  for (auto& [index, c] : by_place) {
    c.matched_query_faces = static_cast<int>(matched_faces[index].size());
    if (c.matched_query_faces >= options.min_face_matches) candidates.push_back(std::move(c));
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const PlaceCandidate& a, const PlaceCandidate& b) { return a.votes > b.votes; });
  if (candidates.size() > static_cast<std::size_t>(std::max(0, options.max_candidates)))
    candidates.resize(static_cast<std::size_t>(std::max(0, options.max_candidates)));
  return candidates;
}

}  // namespace cairn
