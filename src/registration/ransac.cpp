#include "adit/registration/ransac.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "adit/registration/downsample.hpp"
#include "adit/registration/parallel.hpp"

namespace adit::registration {
namespace {

constexpr int kBlock = 256;         // samples per RNG stream
constexpr int kBlocksPerRound = 8;  // blocks merged before the stopping rule is re-evaluated
constexpr int kCandidatesPerBlock = 16;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Candidate {
  Eigen::Isometry3d T;
  int inliers = 0;
  long long order = 0;  // global sample number: a deterministic tie-break
};

struct BlockOut {
  std::vector<Candidate> candidates;  // best by inliers, at most kCandidatesPerBlock
  int best_inliers = 0;
  long long degenerate = 0, edge = 0, few = 0;
};

struct Problem {
  Eigen::Matrix3Xf src, dst;  // correspondence endpoints, column per correspondence
  // The same endpoints one coordinate per array, for the inlier count (vectorised); the
  // columns stay for the samples, which read a few random endpoints each.
  std::array<std::vector<float>, 3> src_xyz, dst_xyz;
  int n = 0;
};

bool fit_4dof(const int* idx, int k, const Problem& P, Eigen::Isometry3d& T) {
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i) {
    ms += P.src.col(idx[i]).cast<double>();
    mt += P.dst.col(idx[i]).cast<double>();
  }
  ms /= k, mt /= k;
  double sdot = 0, scross = 0, spread = 0;
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector2d a = (P.src.col(idx[i]).cast<double>() - ms).head<2>();
    const Eigen::Vector2d b = (P.dst.col(idx[i]).cast<double>() - mt).head<2>();
    sdot += a.dot(b);
    scross += a.x() * b.y() - a.y() * b.x();
    spread += a.squaredNorm();
  }
  if (spread < 1e-4) return false;  // horizontal spread under 1 cm: yaw undefined
  const double yaw = std::atan2(scross, sdot);
  T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = mt - T.linear() * ms;
  return true;
}

bool fit_6dof(const int* idx, int k, const Problem& P, Eigen::Isometry3d& T) {
  Eigen::Matrix3Xd s(3, k), t(3, k);
  for (int i = 0; i < k; ++i) {
    s.col(i) = P.src.col(idx[i]).cast<double>();
    t.col(i) = P.dst.col(idx[i]).cast<double>();
  }
  // Collinear (or coincident) samples leave a rotation about their line free.
  const Eigen::Matrix3Xd sc = s.colwise() - s.rowwise().mean();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(sc).singularValues();
  if (sv(1) < 1e-2) return false;
  const Eigen::Matrix4d M = Eigen::umeyama(s, t, false);
  if (!M.allFinite()) return false;
  T.matrix() = M;
  return true;
}

// Every sample that passes the cheap checks pays for this over all correspondences (2-point
// gravity-aligned samples pass them more often than 3-point ones): written for the vectoriser.
int count_inliers(const Problem& P, const Eigen::Isometry3d& T, float d2) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float *sx = P.src_xyz[0].data(), *sy = P.src_xyz[1].data(), *sz = P.src_xyz[2].data();
  const float *dx = P.dst_xyz[0].data(), *dy = P.dst_xyz[1].data(), *dz = P.dst_xyz[2].data();
  int count = 0;
  for (int i = 0; i < P.n; ++i) {
    const float ex = R(0, 0) * sx[i] + R(0, 1) * sy[i] + R(0, 2) * sz[i] + t.x() - dx[i];
    const float ey = R(1, 0) * sx[i] + R(1, 1) * sy[i] + R(1, 2) * sz[i] + t.y() - dy[i];
    const float ez = R(2, 0) * sx[i] + R(2, 1) * sy[i] + R(2, 2) * sz[i] + t.z() - dz[i];
    count += ex * ex + ey * ey + ez * ez < d2 ? 1 : 0;
  }
  return count;
}

void run_block(long long block, int samples, const Problem& P, const RansacConfig& cfg,
               int threshold, BlockOut& out) {
  std::mt19937_64 rng(splitmix64(cfg.seed ^ splitmix64(static_cast<std::uint64_t>(block))));
  std::uniform_int_distribution<int> pick(0, P.n - 1);
  const int k = cfg.model == RansacModel::gravity_4dof ? 2 : cfg.sample_size;
  const float d2 = static_cast<float>(cfg.inlier_distance * cfg.inlier_distance);
  const double eps = cfg.edge_length_ratio;
  const bool gravity = cfg.model == RansacModel::gravity_4dof;
  const auto vertical_tol = static_cast<float>(cfg.vertical_tolerance);
  std::array<int, 4> idx{};
  for (int it = 0; it < samples; ++it) {
    bool repeated = false;
    for (int i = 0; i < k; ++i) {
      idx[i] = pick(rng);
      for (int j = 0; j < i; ++j) repeated |= idx[j] == idx[i];
    }
    if (repeated) {
      ++out.degenerate;
      continue;
    }
    bool edges_ok = true;
    for (int i = 0; i < k && edges_ok; ++i) {
      for (int j = i + 1; j < k; ++j) {
        const float ls = (P.src.col(idx[i]) - P.src.col(idx[j])).norm();
        const float lt = (P.dst.col(idx[i]) - P.dst.col(idx[j])).norm();
        const float hi = std::max(ls, lt);
        if (!(hi > 0.f) || std::min(ls, lt) < eps * hi) {
          edges_ok = false;
          break;
        }
        // Tilt fixed: the height difference of a pair survives the transform.
        if (gravity && vertical_tol >= 0.f) {
          const float dzs = P.src(2, idx[i]) - P.src(2, idx[j]);
          const float dzt = P.dst(2, idx[i]) - P.dst(2, idx[j]);
          if (std::abs(dzs - dzt) > std::max(vertical_tol, (1.f - static_cast<float>(eps)) * hi)) {
            edges_ok = false;
            break;
          }
        }
      }
    }
    if (!edges_ok) {
      ++out.edge;
      continue;
    }
    Eigen::Isometry3d T;
    const bool ok = cfg.model == RansacModel::gravity_4dof ? fit_4dof(idx.data(), k, P, T)
                                                           : fit_6dof(idx.data(), k, P, T);
    if (!ok) {
      ++out.degenerate;
      continue;
    }
    const int inl = count_inliers(P, T, d2);
    out.best_inliers = std::max(out.best_inliers, inl);
    if (inl < threshold) {
      ++out.few;
      continue;
    }
    const long long order = block * kBlock + it;
    auto& c = out.candidates;
    if (static_cast<int>(c.size()) < kCandidatesPerBlock) {
      c.push_back({T, inl, order});
    } else {
      auto worst = std::min_element(c.begin(), c.end(), [](const auto& a, const auto& b) {
        return a.inliers < b.inliers || (a.inliers == b.inliers && a.order > b.order);
      });
      if (inl > worst->inliers) *worst = {T, inl, order};
    }
  }
}

// Local optimisation of a hypothesis that passed the cheap checks: refit on its
// correspondence inliers, twice, at the inlier distance and then at half of it.
Eigen::Isometry3d refine(const Problem& P, const Eigen::Isometry3d& T0, const RansacConfig& cfg) {
  Eigen::Isometry3d T = T0;
  std::vector<int> in;
  for (const double d : {cfg.inlier_distance, 0.5 * cfg.inlier_distance}) {
    const Eigen::Matrix3f R = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    const float d2 = static_cast<float>(d * d);
    in.clear();
    for (int i = 0; i < P.n; ++i)
      if (((R * P.src.col(i) + t) - P.dst.col(i)).squaredNorm() < d2) in.push_back(i);
    const int k = static_cast<int>(in.size());
    Eigen::Isometry3d next;
    const bool ok = cfg.model == RansacModel::gravity_4dof
                        ? fit_4dof(in.data(), k, P, next)
                        : k >= 3 && fit_6dof(in.data(), k, P, next);
    if (!ok || k < 3) break;
    T = next;
  }
  return T;
}

// Fitness and RMSE of h on `source`; true when the subset decided. When h must reach `bar` to
// matter (the worst kept fitness, 0: anything matters), an evenly spread subset of
// cfg.preemptive_points decides first: a fitness that falls short of the bar by preemptive_sigmas
// binomial standard errors there is taken as is, and the rest of the points are not looked at.
bool validate(const Points& source, const PointIndex& target, const RansacConfig& cfg, double bar,
              RansacCandidate& h) {
  const Eigen::Matrix3f R = h.T_target_source.linear().cast<float>();
  const Eigen::Vector3f t = h.T_target_source.translation().cast<float>();
  const auto df = static_cast<float>(cfg.validation_distance);
  const std::size_t n = source.size();
  const std::size_t m = static_cast<std::size_t>(std::max(0, cfg.preemptive_points));
  const std::size_t stride = bar > 0 && m > 0 && m < n ? n / m : 1;
  std::size_t in = 0, seen = 0;
  double sq = 0;
  auto visit = [&](std::size_t i) {
    const Neighbor nb = target.nearest(R * source[i] + t, df);
    ++seen;
    if (!nb.found()) return;
    ++in;
    sq += nb.squared_distance;
  };
  if (stride > 1) {
    for (std::size_t i = 0; i < n; i += stride) visit(i);
    const double f = static_cast<double>(in) / static_cast<double>(seen);
    const double se = std::sqrt(bar * (1 - bar) / static_cast<double>(seen));
    if (f + cfg.preemptive_sigmas * se < bar) {
      h.fitness = f;
      h.rmse = in > 0 ? std::sqrt(sq / static_cast<double>(in)) : 0.0;
      return true;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (i % stride != 0) visit(i);
  } else {
    for (std::size_t i = 0; i < n; ++i) visit(i);
  }
  h.fitness = static_cast<double>(in) / static_cast<double>(n);
  h.rmse = in > 0 ? std::sqrt(sq / static_cast<double>(in)) : 0.0;
  return false;
}

bool better(const RansacCandidate& a, const RansacCandidate& b) {
  if (a.fitness != b.fitness) return a.fitness > b.fitness;
  if (a.rmse != b.rmse) return a.rmse < b.rmse;
  return a.correspondence_inliers > b.correspondence_inliers;
}

// Keeps `kept` sorted best first and pairwise distinct, at most K long.
void insert_distinct(std::vector<RansacCandidate>& kept, const RansacCandidate& h,
                     const RansacConfig& cfg) {
  for (auto& k : kept) {
    if (!distinct(k.T_target_source, h.T_target_source, cfg)) {
      if (better(h, k)) k = h;
      std::stable_sort(kept.begin(), kept.end(), better);
      // A replacement may now sit close to another kept one: keep the better of those.
      for (std::size_t i = 0; i < kept.size(); ++i)
        for (std::size_t j = kept.size(); j-- > i + 1;)
          if (!distinct(kept[i].T_target_source, kept[j].T_target_source, cfg))
            kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(j));
      return;
    }
  }
  kept.push_back(h);
  std::stable_sort(kept.begin(), kept.end(), better);
  if (static_cast<int>(kept.size()) > cfg.num_hypotheses) kept.resize(cfg.num_hypotheses);
}

long long required_iterations(double w, int n, double p, long long cap) {
  if (w <= 0.0) return cap;
  if (w >= 1.0) return 1;
  const double denom = std::log(1.0 - std::pow(w, n));
  if (!(denom < 0.0)) return cap;
  const double N = std::ceil(std::log(1.0 - p) / denom);
  return N >= static_cast<double>(cap) ? cap : std::max(1LL, static_cast<long long>(N));
}

void check(const Points& source, const PointIndex& target, const Correspondences& corr,
           const RansacConfig& cfg) {
  if (cfg.model == RansacModel::rigid_6dof && (cfg.sample_size < 3 || cfg.sample_size > 4))
    throw std::invalid_argument("ransac: sample_size must be 3 or 4");
  if (!(cfg.edge_length_ratio >= 0.0 && cfg.edge_length_ratio <= 1.0))
    throw std::invalid_argument("ransac: edge_length_ratio must be in [0, 1]");
  if (!(cfg.inlier_distance > 0.0) || !(cfg.validation_distance > 0.0))
    throw std::invalid_argument("ransac: inlier and validation distances must be positive");
  if (!(cfg.confidence > 0.0 && cfg.confidence < 1.0))
    throw std::invalid_argument("ransac: confidence must be in (0, 1)");
  if (cfg.preemptive_points < 0 || !(cfg.preemptive_sigmas >= 0) ||
      !std::isfinite(cfg.preemptive_sigmas))
    throw std::invalid_argument("ransac: preemptive_points and preemptive_sigmas must be >= 0");
  if (cfg.max_iterations < 1 || cfg.max_validations < 1 || cfg.num_hypotheses < 1)
    throw std::invalid_argument("ransac: max_iterations, max_validations, num_hypotheses >= 1");
  if (!(cfg.distinct_translation >= 0.0) || !(cfg.distinct_rotation_deg >= 0.0))
    throw std::invalid_argument("ransac: distinctness thresholds must be >= 0");
  if (source.empty()) throw std::invalid_argument("ransac: source is empty");
  const auto ns = static_cast<int>(source.size());
  const auto nt = static_cast<int>(target.size());
  for (std::size_t i = 0; i < corr.size(); ++i) {
    if (corr[i].source < 0 || corr[i].source >= ns || corr[i].target < 0 || corr[i].target >= nt)
      throw std::invalid_argument("ransac: correspondence " + std::to_string(i) +
                                  " indexes outside the clouds");
  }
  for (std::size_t i = 0; i < source.size(); ++i)
    if (!source[i].allFinite())
      throw std::invalid_argument("ransac: source point " + std::to_string(i) + " is not finite");
}

// The correspondences' endpoints, as columns and as coordinate arrays.
Problem make_problem(const Points& source, const PointIndex& target,
                     const Correspondences& correspondences) {
  Problem P;
  P.n = static_cast<int>(correspondences.size());
  P.src.resize(3, P.n);
  P.dst.resize(3, P.n);
  for (int i = 0; i < P.n; ++i) {
    P.src.col(i) = source[static_cast<std::size_t>(correspondences[i].source)];
    P.dst.col(i) = target.points()[static_cast<std::size_t>(correspondences[i].target)];
  }
  if (!P.src.allFinite() || !P.dst.allFinite())
    throw std::invalid_argument("ransac: correspondence endpoints are not finite");
  for (int c = 0; c < 3; ++c) {
    P.src_xyz[c].resize(static_cast<std::size_t>(P.n));
    P.dst_xyz[c].resize(static_cast<std::size_t>(P.n));
    for (int i = 0; i < P.n; ++i) {
      P.src_xyz[c][static_cast<std::size_t>(i)] = P.src(c, i);
      P.dst_xyz[c][static_cast<std::size_t>(i)] = P.dst(c, i);
    }
  }
  return P;
}

// What a search keeps between rounds.
struct Search {
  std::vector<RansacCandidate> kept;
  std::vector<Eigen::Isometry3d> validated;
  int best_inliers = 0;
  long long needed = 0;
  long long block = 0;
  RansacStats stats;
};

// One round: blocks of samples drawn independently (in parallel), merged in block order; the
// candidates, most inliers first.
std::vector<Candidate> draw_round(const Problem& P, const RansacConfig& config, Search& s) {
  RansacStats& st = s.stats;
  std::vector<BlockOut> outs;
  std::vector<int> sizes;
  long long planned = st.iterations;
  while (static_cast<int>(sizes.size()) < kBlocksPerRound && planned < s.needed) {
    sizes.push_back(static_cast<int>(std::min<long long>(kBlock, s.needed - planned)));
    planned += sizes.back();
  }
  outs.resize(sizes.size());
  const int threshold = std::max(
      config.min_inliers, static_cast<int>(std::ceil(config.candidate_ratio * s.best_inliers)));
  detail::parallel_chunks(static_cast<int>(sizes.size()), config.num_threads, [&](int b) {
    run_block(s.block + b, sizes[static_cast<std::size_t>(b)], P, config, threshold,
              outs[static_cast<std::size_t>(b)]);
  });
  s.block += static_cast<long long>(sizes.size());
  st.iterations = planned;
  std::vector<Candidate> cands;
  for (const auto& o : outs) {
    st.rejected_degenerate += o.degenerate;
    st.rejected_edge_length += o.edge;
    st.rejected_inliers += o.few;
    s.best_inliers = std::max(s.best_inliers, o.best_inliers);
    cands.insert(cands.end(), o.candidates.begin(), o.candidates.end());
  }
  std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
    return a.inliers > b.inliers || (a.inliers == b.inliers && a.order < b.order);
  });
  return cands;
}

// The candidates worth validating (sequentially, cheaply): enough inliers for the round,
// distinct from every pose validated so far, within the validation budget.
std::vector<RansacCandidate> select_round(const std::vector<Candidate>& cands, const Problem& P,
                                          const RansacConfig& config, Search& s) {
  RansacStats& st = s.stats;
  const int round_threshold = std::max(
      config.min_inliers, static_cast<int>(std::ceil(config.candidate_ratio * s.best_inliers)));
  std::vector<RansacCandidate> chosen;
  for (const auto& c : cands) {
    if (c.inliers < round_threshold) {
      ++st.rejected_inliers;
      continue;
    }
    const bool dup = std::any_of(s.validated.begin(), s.validated.end(),
                                 [&](const auto& v) { return !distinct(v, c.T, config); });
    if (dup) {
      ++st.duplicates;
      continue;
    }
    if (st.validations + static_cast<long long>(chosen.size()) >= config.max_validations) break;
    RansacCandidate h;
    h.T_target_source = c.T;
    h.correspondence_inliers = c.inliers;
    h.inlier_ratio = static_cast<double>(c.inliers) / P.n;
    chosen.push_back(h);
    s.validated.push_back(c.T);
  }
  return chosen;
}

// Each chosen pose refined on its correspondences and validated (in parallel), then kept
// among the best distinct ones.
void validate_round(std::vector<RansacCandidate>& chosen, const Problem& P,
                    const Points& validation_points, const PointIndex& target,
                    const RansacConfig& config, Search& s) {
  // What a hypothesis must reach to enter a full `kept`: the worst kept one's fitness.
  const double bar =
      static_cast<int>(s.kept.size()) >= config.num_hypotheses && config.preemptive_points > 0
          ? s.kept.back().fitness
          : 0.0;
  std::vector<char> preempted(chosen.size(), 0);
  detail::parallel_chunks(static_cast<int>(chosen.size()), config.num_threads, [&](int i) {
    RansacCandidate& h = chosen[static_cast<std::size_t>(i)];
    h.T_target_source = refine(P, h.T_target_source, config);
    const float d2 = static_cast<float>(config.inlier_distance * config.inlier_distance);
    h.correspondence_inliers = count_inliers(P, h.T_target_source, d2);
    h.inlier_ratio = static_cast<double>(h.correspondence_inliers) / P.n;
    preempted[static_cast<std::size_t>(i)] = validate(validation_points, target, config, bar, h);
  });
  s.stats.validations += static_cast<long long>(chosen.size());
  s.stats.preempted += std::count(preempted.begin(), preempted.end(), 1);
  for (const auto& h : chosen) insert_distinct(s.kept, h, config);
}

}  // namespace

bool distinct(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const RansacConfig& cfg) {
  const Eigen::Isometry3d d = a.inverse() * b;
  const double angle = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / std::numbers::pi;
  return (a.translation() - b.translation()).norm() > cfg.distinct_translation ||
         angle > cfg.distinct_rotation_deg;
}

RansacResult ransac(const Points& source, const PointIndex& target,
                    const Correspondences& correspondences, const RansacConfig& config) {
  check(source, target, correspondences, config);
  RansacResult result;
  const int k = config.model == RansacModel::gravity_4dof ? 2 : config.sample_size;
  if (static_cast<int>(correspondences.size()) < k) return result;
  const Problem P = make_problem(source, target, correspondences);
  const Points validation_points = evenly_spaced(source, config.max_validation_points);
  Search s;
  s.needed = config.max_iterations;
  while (s.stats.iterations < s.needed && s.stats.validations < config.max_validations) {
    const std::vector<Candidate> cands = draw_round(P, config, s);
    std::vector<RansacCandidate> chosen = select_round(cands, P, config, s);
    validate_round(chosen, P, validation_points, target, config, s);
    if (!s.kept.empty())
      s.needed = std::max<long long>(required_iterations(s.kept.front().inlier_ratio, k,
                                                         config.confidence, config.max_iterations),
                                     std::min(config.min_iterations, config.max_iterations));
  }
  s.stats.required_iterations = s.needed;
  result.stats = s.stats;
  result.hypotheses = std::move(s.kept);
  return result;
}

}  // namespace adit::registration
