#include "adit/slam/place_recognition.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace adit::slam {
namespace {

// Mean and spread of the valid 33-bin histograms, scaled to unit length.
Eigen::VectorXf describe(const registration::FpfhResult& f, std::size_t& valid) {
  constexpr int n = registration::kFpfhBins;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n), sq = Eigen::VectorXd::Zero(n);
  valid = 0;
  for (Eigen::Index i = 0; i < f.features.cols(); ++i) {
    if (!f.valid[static_cast<std::size_t>(i)]) continue;
    const Eigen::VectorXd h = f.features.col(i).cast<double>();
    sum += h;
    sq += h.cwiseProduct(h);
    ++valid;
  }
  Eigen::VectorXf d = Eigen::VectorXf::Zero(2 * n);
  if (valid == 0) return d;
  const Eigen::VectorXd mean = sum / static_cast<double>(valid);
  const Eigen::VectorXd var = (sq / static_cast<double>(valid) - mean.cwiseProduct(mean));
  d.head(n) = mean.cast<float>();
  d.tail(n) = var.cwiseMax(0.0).cwiseSqrt().cast<float>();
  const float norm = d.norm();
  if (norm > 0) d /= norm;
  return d;
}

bool near_excluded(std::size_t from, std::size_t to, const std::vector<LoopCandidate>& exclude,
                   std::size_t window) {
  const auto close = [window](std::size_t a, std::size_t b) {
    return (a > b ? a - b : b - a) <= window;
  };
  return std::any_of(exclude.begin(), exclude.end(), [&](const LoopCandidate& e) {
    return close(e.from, from) && close(e.to, to);
  });
}

}  // namespace

std::size_t PlaceDescriptors::find(std::size_t keyframe) const {
  const auto it = std::lower_bound(keyframes.begin(), keyframes.end(), keyframe);
  return it != keyframes.end() && *it == keyframe ? static_cast<std::size_t>(it - keyframes.begin())
                                                  : keyframes.size();
}

PlaceDescriptors describe_places(const std::vector<Keyframe>& kfs,
                                 const std::vector<Eigen::Isometry3d>& T,
                                 const LoopClosureConfig& loops, const PlaceRecognitionConfig& c) {
  if (kfs.empty()) throw std::invalid_argument("place recognition: no keyframes");
  if (kfs.size() != T.size())
    throw std::invalid_argument("place recognition: one pose per keyframe needed (" +
                                std::to_string(kfs.size()) + " keyframes, " +
                                std::to_string(T.size()) + " poses)");
  if (c.stride < 1 || c.neighbours < 1 || !(c.min_path_m > 0) || !(c.max_ambiguity_ratio > 0))
    throw std::invalid_argument(
        "place recognition: stride, neighbours, min path and max ambiguity ratio must be > 0");
  PlaceDescriptors out;
  for (std::size_t k = 0; k < kfs.size(); k += c.stride) {
    registration::Points pts = submap(kfs, T, k, loops);
    if (pts.size() < c.min_features) continue;
    registration::Viewpoints views;
    const std::size_t lo = k >= loops.submap_keyframes ? k - loops.submap_keyframes : 0;
    const std::size_t hi = std::min(kfs.size() - 1, k + loops.submap_keyframes);
    for (std::size_t n = lo; n <= hi; ++n)
      views.positions.push_back((T[k].inverse() * T[n]).translation().cast<float>());
    registration::PreparedCloud prepared =
        registration::prepare_cloud(pts, views, true, c.registration);
    std::size_t valid = 0;
    Eigen::VectorXf d = describe(prepared.fpfh, valid);
    if (valid < c.min_features) continue;
    out.keyframes.push_back(k);
    out.descriptors.push_back(std::move(d));
    out.submaps.push_back(std::move(pts));
    out.prepared.push_back(std::move(prepared));
  }
  return out;
}

std::vector<LoopCandidate> place_candidates(const std::vector<Keyframe>& kfs,
                                            const std::vector<Eigen::Isometry3d>& T,
                                            const PlaceDescriptors& places,
                                            const std::vector<LoopCandidate>& exclude,
                                            const PlaceRecognitionConfig& c) {
  if (kfs.size() != T.size())
    throw std::invalid_argument("place recognition: one pose per keyframe needed");
  if (places.keyframes.size() != places.descriptors.size())
    throw std::invalid_argument("place recognition: descriptors do not match their keyframes");
  for (std::size_t k : places.keyframes)
    if (k >= kfs.size())
      throw std::invalid_argument("place recognition: descriptor of keyframe " + std::to_string(k) +
                                  " of " + std::to_string(kfs.size()));
  std::vector<LoopCandidate> out;
  for (std::size_t q = 0; q < places.keyframes.size(); ++q) {
    const std::size_t j = places.keyframes[q];
    std::vector<LoopCandidate> mine;
    for (std::size_t p = 0; p < q; ++p) {
      const std::size_t i = places.keyframes[p];
      const double gap = kfs[j].path_m - kfs[i].path_m;
      if (gap < c.min_path_m) break;  // path length only grows with the index
      if (near_excluded(i, j, exclude, c.exclude_window)) continue;
      const double d = (T[j].translation() - T[i].translation()).norm();
      if (d > c.overlap_m + c.max_drift_m + c.max_drift_per_m * gap) continue;  // cannot overlap
      mine.push_back({i, j, gap, d, LoopSource::place_recognition,
                      (places.descriptors[q] - places.descriptors[p]).norm()});
    }
    const auto by_descriptor = [](const LoopCandidate& a, const LoopCandidate& b) {
      return a.descriptor_distance < b.descriptor_distance;
    };
    std::sort(mine.begin(), mine.end(), by_descriptor);
    if (mine.size() > c.neighbours) mine.resize(c.neighbours);
    out.insert(out.end(), mine.begin(), mine.end());
  }
  std::stable_sort(out.begin(), out.end(), [](const LoopCandidate& a, const LoopCandidate& b) {
    return a.descriptor_distance < b.descriptor_distance;
  });
  if (out.size() > c.max_candidates) out.resize(c.max_candidates);
  return out;
}

LoopResult verify_place(const PlaceDescriptors& places, const std::vector<Eigen::Isometry3d>& T,
                        const LoopCandidate& cand, const LoopClosureConfig& loops,
                        const PlaceRecognitionConfig& c) {
  const std::size_t a = places.find(cand.from), b = places.find(cand.to);
  if (cand.from >= T.size() || cand.to >= T.size() || a >= places.keyframes.size() ||
      b >= places.keyframes.size() || places.submaps.size() != places.keyframes.size() ||
      places.prepared.size() != places.keyframes.size())
    throw std::invalid_argument("place recognition: keyframe " + std::to_string(cand.from) +
                                " or " + std::to_string(cand.to) + " is not described");
  LoopResult r;
  r.candidate = cand;
  const registration::GlobalRegistrationResult g =
      registration::register_prepared(places.prepared[b], places.prepared[a], c.registration);
  if (!g.found()) {
    r.reason = "global registration found no pose";
    return r;
  }
  const Eigen::Isometry3d T_guess = g.best().refined.T_target_source;
  if (g.ambiguity_ratio > c.max_ambiguity_ratio) {
    r.T_from_to = T_guess;
    r.ambiguity_ratio = g.ambiguity_ratio;
    r.reason = loop_reason("ambiguous: registration score ratio %.2f > %.2f", g.ambiguity_ratio,
                           c.max_ambiguity_ratio);
    return r;
  }
  r = refine_loop(places.submaps[a], places.submaps[b], cand, T_guess, loops);
  r.ambiguity_ratio = g.ambiguity_ratio;
  const Eigen::Isometry3d T_est = T[cand.from].inverse() * T[cand.to];
  r.correction_m = (r.T_from_to.translation() - T_est.translation()).norm();
  const double turn =
      Eigen::AngleAxisd(r.T_from_to.rotation().transpose() * T_est.rotation()).angle();
  const double max_m = c.max_drift_m + c.max_drift_per_m * cand.path_gap_m;
  const double max_rad = c.max_drift_rad + c.max_drift_rad_per_m * cand.path_gap_m;
  // The look-alike gate first: a pose that can slide is no loop, whatever its fitness.
  const bool aligned = r.fitness > 0;  // refine_loop ran its ICP
  if (aligned && r.min_eigenvalue < c.min_eigenvalue)
    r.reason = loop_reason("weak direction: information eigenvalue %.4f < %.4f (may slide)",
                           r.min_eigenvalue, c.min_eigenvalue);
  else if (!r.accepted)
    return r;
  else if (r.correction_m > max_m)
    r.reason = loop_reason("correction %.2f m > drift bound %.2f m", r.correction_m, max_m);
  else if (turn > max_rad)
    r.reason = loop_reason("rotation correction %.1f deg > drift bound %.1f deg", turn * 180 / M_PI,
                           max_rad * 180 / M_PI);
  if (!r.reason.empty()) {
    r.accepted = false;
    r.information = registration::Matrix6d::Zero();
  }
  return r;
}

}  // namespace adit::slam
