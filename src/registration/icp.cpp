#include "adit/registration/icp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "adit/registration/parallel.hpp"
#include "adit/registration/skew.hpp"

namespace adit::registration {
namespace {

constexpr int kChunk = 2048;  // points per reduction chunk (fixed: results independent of threads)
constexpr std::size_t kMinInliers = 6;

// A step's sums (point-to-point steps and information share PlaneSums' H, g and info), and
// the squared Euclidean nearest-neighbour distances of the inliers.
struct Accum {
  PlaneSums s;
  double sq = 0.0;
  void add(const Accum& o) {
    s += o.s;
    sq += o.sq;
  }
};

Accum evaluate(const Points& source, const PointIndex& target, const Normals& normals,
               const Eigen::Isometry3d& T, const IcpConfig& cfg) {
  const int n = static_cast<int>(source.size());
  const int chunks = (n + kChunk - 1) / kChunk;
  std::vector<Accum> parts(static_cast<std::size_t>(chunks));
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  const float max_d = static_cast<float>(cfg.max_correspondence_distance);
  const bool plane = cfg.method == IcpMethod::point_to_plane;
  const bool have_normals = !normals.empty();
  detail::parallel_chunks(chunks, cfg.num_threads, [&](int c) {
    Accum& acc = parts[static_cast<std::size_t>(c)];
    const int end = std::min(n, (c + 1) * kChunk);
    for (int i = c * kChunk; i < end; ++i) {
      const Eigen::Vector3d rp = R * source[static_cast<std::size_t>(i)].cast<double>();
      const Eigen::Vector3d p = rp + t;
      const Neighbor nb = target.nearest(p.cast<float>(), max_d);
      if (!nb.found()) continue;
      if (have_normals && !normals[static_cast<std::size_t>(nb.index)].allFinite()) continue;
      const Eigen::Vector3d q = target.points()[static_cast<std::size_t>(nb.index)].cast<double>();
      const Eigen::Vector3d d = p - q;
      acc.sq += d.squaredNorm();
      if (have_normals) {
        const Eigen::Vector3d nq = normals[static_cast<std::size_t>(nb.index)].cast<double>();
        const double r = nq.dot(d);
        acc.s.add(rp, nq, r, plane ? kernel_weight(cfg.kernel, cfg.kernel_scale, r) : 0.0);
      } else {
        acc.s.add_point(rp);
      }
      if (!plane || !have_normals) {
        Eigen::Matrix<double, 3, 6> J;
        J << Eigen::Matrix3d::Identity(), -skew(rp);
        const Matrix6d JtJ = J.transpose() * J;
        if (!have_normals) acc.s.info += JtJ;
        if (!plane) {
          const double w = kernel_weight(cfg.kernel, cfg.kernel_scale, d.norm());
          acc.s.H += w * JtJ;
          acc.s.g.noalias() += w * J.transpose() * d;
        }
      }
    }
  });
  Accum total;
  for (const auto& p : parts) total.add(p);
  return total;
}

// The tilt prior's two residuals, the x and y of a = R e_z, with their Jacobians in the
// left perturbation (d a = w x a), weighed by (rms / tilt_sigma)^2.
void add_tilt_prior(Accum& acc, const Eigen::Matrix3d& R, const IcpConfig& cfg) {
  if (!(cfg.tilt_sigma > 0.0) || acc.s.n == 0) return;
  const Eigen::Vector3d a = R.col(2);
  const double rms = std::max(std::sqrt(acc.sq / static_cast<double>(acc.s.n)), 0.01);
  const double lambda = (rms / cfg.tilt_sigma) * (rms / cfg.tilt_sigma);
  Vector6d jx, jy;
  jx << 0, 0, 0, 0, a.z(), -a.y();
  jy << 0, 0, 0, -a.z(), 0, a.x();
  const Matrix6d JtJ = jx * jx.transpose() + jy * jy.transpose();
  acc.s.H.noalias() += lambda * JtJ;
  acc.s.g.noalias() += lambda * (a.x() * jx + a.y() * jy);
  acc.s.info.noalias() += lambda * JtJ;
}

void validate(const Points& source, const PointIndex& target, const Normals& normals,
              const IcpConfig& cfg) {
  if (source.empty()) throw std::invalid_argument("align_icp: source is empty");
  if (!normals.empty() && normals.size() != target.size())
    throw std::invalid_argument("align_icp: target normals (" + std::to_string(normals.size()) +
                                ") do not match target points (" + std::to_string(target.size()) +
                                ")");
  if (cfg.method == IcpMethod::point_to_plane && normals.empty())
    throw std::invalid_argument("align_icp: point_to_plane needs target normals");
  if (!(cfg.max_correspondence_distance > 0.0) || !std::isfinite(cfg.max_correspondence_distance))
    throw std::invalid_argument("align_icp: max_correspondence_distance must be positive");
  if (cfg.max_iterations < 0) throw std::invalid_argument("align_icp: max_iterations < 0");
  if (!(cfg.relative_rmse >= 0.0)) throw std::invalid_argument("align_icp: relative_rmse < 0");
  if (!(cfg.min_step >= 0.0) || !std::isfinite(cfg.min_step))
    throw std::invalid_argument("align_icp: min_step must be finite and >= 0");
  if (cfg.kernel != RobustKernel::none && !(cfg.kernel_scale > 0.0))
    throw std::invalid_argument("align_icp: kernel_scale must be positive");
  if (!(cfg.tilt_sigma >= 0.0) || !std::isfinite(cfg.tilt_sigma))
    throw std::invalid_argument("align_icp: tilt_sigma must be finite and >= 0");
  for (std::size_t i = 0; i < source.size(); ++i)
    if (!source[i].allFinite())
      throw std::invalid_argument("align_icp: source point " + std::to_string(i) +
                                  " is not finite");
}

void fill(IcpResult& out, const Accum& a, std::size_t source_size, const IcpConfig& cfg) {
  out.num_inliers = a.s.n;
  out.fitness = static_cast<double>(a.s.n) / static_cast<double>(source_size);
  out.inlier_rmse = a.s.n > 0 ? std::sqrt(a.sq / static_cast<double>(a.s.n)) : 0.0;
  out.information = a.s.information(cfg.information);
}

// The largest distance of a source point from the source frame's origin (m), about which
// a step's rotation turns the source.
double radius_about_origin(const Points& source) {
  double r2 = 0;
  for (const auto& p : source) r2 = std::max(r2, p.cast<double>().squaredNorm());
  return std::sqrt(r2);
}

}  // namespace

IcpResult align_icp(const Points& source, const PointIndex& target, const Normals& target_normals,
                    const Eigen::Isometry3d& T_init, const IcpConfig& config) {
  validate(source, target, target_normals, config);
  IcpResult out;
  Eigen::Isometry3d T = T_init;
  Accum cur = evaluate(source, target, target_normals, T, config);
  add_tilt_prior(cur, T.linear(), config);
  const double radius = config.min_step > 0 ? radius_about_origin(source) : 0.0;
  for (int it = 0; it < config.max_iterations && cur.s.n >= kMinInliers; ++it) {
    // A tiny Levenberg term keeps steps bounded along unconstrained directions (a drift's axis).
    Matrix6d H = cur.s.H;
    H.diagonal().array() += 1e-9 * std::max(H.trace(), 1e-12);
    const Vector6d delta = -H.ldlt().solve(cur.s.g);
    if (!delta.allFinite()) break;
    const Eigen::Vector3d w = delta.tail<3>();
    const double angle = w.norm();
    Eigen::Isometry3d next = Eigen::Isometry3d::Identity();
    const Eigen::Matrix3d dR = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                         : Eigen::Matrix3d::Identity();
    next.linear() = dR * T.linear();
    next.translation() = T.translation() + delta.head<3>();
    Accum nxt = evaluate(source, target, target_normals, next, config);
    if (nxt.s.n < kMinInliers) break;
    add_tilt_prior(nxt, next.linear(), config);
    T = next;
    ++out.iterations;
    const double rmse0 = std::sqrt(cur.sq / static_cast<double>(cur.s.n));
    const double rmse1 = std::sqrt(nxt.sq / static_cast<double>(nxt.s.n));
    const double d_rmse = std::abs(rmse1 - rmse0) / std::max(rmse0, 1e-12);
    const double d_fit = std::abs(static_cast<double>(nxt.s.n) - static_cast<double>(cur.s.n)) /
                         static_cast<double>(source.size());
    cur = std::move(nxt);
    const double moved = delta.head<3>().norm() + angle * radius;
    if ((d_rmse < config.relative_rmse && d_fit < config.relative_rmse) ||
        (delta.head<3>().norm() < 1e-9 && angle < 1e-10) || moved < config.min_step) {
      out.converged = true;
      break;
    }
  }
  out.T_target_source = T;
  fill(out, cur, source.size(), config);
  return out;
}

}  // namespace adit::registration
