#include "adit/slam/pose_graph.hpp"

#include "pose_graph_costs.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace adit::slam {
namespace {

using registration::Matrix6d;
using registration::Vector6d;
using namespace pose_graph_costs;
constexpr double kGraduation[] = {1000.0, 100.0, 10.0, 1.0};

double rms(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids, int per) {
  if (ids.empty()) return 0.0;
  ceres::Problem::EvaluateOptions o;
  o.residual_blocks = ids;
  o.apply_loss_function = false;
  double cost = 0;
  problem.Evaluate(o, &cost, nullptr, nullptr, nullptr);
  return std::sqrt(2.0 * cost / static_cast<double>(ids.size() * static_cast<std::size_t>(per)));
}

}  // namespace

Vector6d edge_error(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B,
                    const PoseGraphEdge& edge) {
  const Eigen::Isometry3d pred = A.inverse() * B;
  Vector6d e;
  e.head<3>() = pred.translation() - edge.T_from_to.translation();
  const Eigen::AngleAxisd aa(pred.rotation() * edge.T_from_to.rotation().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

namespace {

// The graph as a Ceres problem: one quaternion and one translation block per node, and the
// up direction when there are gravity priors; residual blocks kept per kind for their RMS.
class GraphProblem {
 public:
  GraphProblem(const std::vector<Eigen::Isometry3d>& initial, const PoseGraphConfig& config)
      : n_(initial.size()), config_(config), q_(4 * n_), t_(3 * n_) {
    for (std::size_t i = 0; i < n_; ++i) {
      if (!initial[i].matrix().allFinite())
        throw std::invalid_argument("pose graph: initial pose " + std::to_string(i) +
                                    " not finite");
      Eigen::Map<Eigen::Quaterniond> qi(q(i));
      Eigen::Map<Eigen::Vector3d> ti(t(i));
      qi = Eigen::Quaterniond(initial[i].rotation());
      ti = initial[i].translation();
    }
    auto* manifold = new ceres::EigenQuaternionManifold;  // owned by the problem
    for (std::size_t i = 0; i < n_; ++i) {
      problem_.AddParameterBlock(q(i), 4, manifold);
      problem_.AddParameterBlock(t(i), 3);
    }
  }

  void add_edges(const std::vector<PoseGraphEdge>& edges) {
    for (const auto& e : edges) {
      check(e.from, "an edge");
      check(e.to, "an edge");
      if (!e.information.allFinite() || !e.T_from_to.matrix().allFinite())
        throw std::invalid_argument("pose graph: edge with a non-finite pose or information");
      const Eigen::LLT<Matrix6d> llt(0.5 * (e.information + e.information.transpose()));
      if (llt.info() != Eigen::Success)
        throw std::invalid_argument("pose graph: edge " + std::to_string(e.from) + "-" +
                                    std::to_string(e.to) + " information not positive definite");
      auto* cost = new ceres::AutoDiffCostFunction<EdgeCost, 6, 4, 3, 4, 3>(
          new EdgeCost{Eigen::Quaterniond(e.T_from_to.rotation()), e.T_from_to.translation(),
                       llt.matrixL().transpose()});
      ceres::LossFunction* loss = nullptr;
      if (e.robust) {
        loop_losses_.push_back(new ceres::LossFunctionWrapper(
            new ceres::CauchyLoss(config_.loop_loss_scale * kGraduation[0]),
            ceres::TAKE_OWNERSHIP));
        loss = loop_losses_.back();
      }
      const auto id = problem_.AddResidualBlock(cost, loss, q(e.from), t(e.from), q(e.to), t(e.to));
      (e.robust ? loop_ : odo_).push_back(id);
    }
  }

  void add_floors(const std::vector<FloorConstraint>& floors) {
    for (const auto& f : floors) {
      check(f.a, "a floor constraint");
      check(f.b, "a floor constraint");
      auto* cost = new ceres::AutoDiffCostFunction<FloorCost, 4, 4, 3, 4, 3>(new FloorCost{
          f.plane_a, f.plane_b, config_.floor_normal_sigma_rad, config_.floor_distance_sigma_m});
      floor_.push_back(problem_.AddResidualBlock(cost, new ceres::HuberLoss(3.0), q(f.a), t(f.a),
                                                 q(f.b), t(f.b)));
    }
  }

  // Gravity priors share one estimated up direction, held fixed when anchors define the world.
  void add_gravity(const std::vector<GravityPrior>& gravity, bool anchored) {
    if (gravity.empty()) return;
    up_world_ = gravity.front().up_in_world.normalized();
    problem_.AddParameterBlock(up_world_.data(), 3, new ceres::SphereManifold<3>);
    for (const auto& g : gravity) {
      check(g.node, "a gravity prior");
      if (!g.up_in_node.allFinite() || !(g.up_in_node.norm() > 0))
        throw std::invalid_argument("pose graph: gravity prior with a zero or non-finite up");
      auto* cost = new ceres::AutoDiffCostFunction<GravityCost, 3, 4, 3>(
          new GravityCost{g.up_in_node.normalized(), config_.gravity_sigma_rad});
      grav_.push_back(
          problem_.AddResidualBlock(cost, new ceres::HuberLoss(3.0), q(g.node), up_world_.data()));
    }
    if (anchored) problem_.SetParameterBlockConstant(up_world_.data());
  }

  // Surveyed points; fewer than three leave the first node to fix the gauge.
  void add_anchors(const std::vector<AnchorPoint>& anchors) {
    for (const auto& a : anchors) {
      check(a.node, "an anchor");
      auto* cost = new ceres::AutoDiffCostFunction<AnchorCost, 3, 4, 3>(
          new AnchorCost{a.point_in_node, a.world, config_.anchor_sigma_m});
      anch_.push_back(
          problem_.AddResidualBlock(cost, new ceres::HuberLoss(3.0), q(a.node), t(a.node)));
    }
    if (n_ > 0 && anchors.size() < 3) {
      problem_.SetParameterBlockConstant(q(0));
      problem_.SetParameterBlockConstant(t(0));
    }
  }

  PoseGraphResult solve() {
    PoseGraphResult r;
    if (n_ > 0 && problem_.NumResidualBlocks() > 0) {
      solve_graduated(r);
    } else {
      r.converged = true;
      r.message = "nothing to optimize";
    }
    for (std::size_t i = 0; i < n_; ++i) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = Eigen::Map<const Eigen::Quaterniond>(q(i)).normalized().toRotationMatrix();
      T.translation() = Eigen::Map<const Eigen::Vector3d>(t(i));
      r.T_world_node.push_back(T);
    }
    return r;
  }

 private:
  double* q(std::size_t i) { return &q_[4 * i]; }
  double* t(std::size_t i) { return &t_[3 * i]; }

  void check(std::size_t i, const char* what) const {
    if (i >= n_)
      throw std::invalid_argument(std::string("pose graph: ") + what + " names node " +
                                  std::to_string(i) + " of " + std::to_string(n_));
  }

  // Graduated robustness: a loop far from the drifted odometry starts hundreds of sigmas
  // off, where a Cauchy loss of a few sigmas would ignore it; the scale shrinks in stages
  // so consistent loops pull the graph in first and an inconsistent one is left out.
  void solve_graduated(PoseGraphResult& r) {
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    options.max_num_iterations = config_.max_iterations;
    options.num_threads = config_.num_threads;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    double initial_cost = -1;
    int iterations = 0;
    for (double g : kGraduation) {
      for (auto* w : loop_losses_)
        w->Reset(new ceres::CauchyLoss(config_.loop_loss_scale * g), ceres::TAKE_OWNERSHIP);
      ceres::Solve(options, &problem_, &summary);
      if (initial_cost < 0) initial_cost = summary.initial_cost;
      iterations += static_cast<int>(summary.iterations.size());
      if (loop_losses_.empty()) break;
    }
    r.initial_cost = initial_cost;
    r.final_cost = summary.final_cost;
    r.iterations = iterations;
    r.converged = summary.termination_type == ceres::CONVERGENCE;
    r.message = summary.BriefReport();
    r.odometry_rms = rms(problem_, odo_, 6);
    r.loop_rms = rms(problem_, loop_, 6);
    r.floor_rms = rms(problem_, floor_, 4);
    r.gravity_rms = rms(problem_, grav_, 3);
    r.anchor_rms = rms(problem_, anch_, 3);
    r.up_world = up_world_.normalized();
  }

  std::size_t n_;
  const PoseGraphConfig& config_;
  std::vector<double> q_, t_;
  Eigen::Vector3d up_world_ = Eigen::Vector3d::UnitZ();
  ceres::Problem problem_;
  std::vector<ceres::ResidualBlockId> odo_, loop_, floor_, grav_, anch_;
  std::vector<ceres::LossFunctionWrapper*> loop_losses_;  // owned by the problem
};

}  // namespace

PoseGraphResult optimize_pose_graph(const std::vector<Eigen::Isometry3d>& initial,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<FloorConstraint>& floors,
                                    const std::vector<GravityPrior>& gravity,
                                    const std::vector<AnchorPoint>& anchors,
                                    const PoseGraphConfig& config) {
  if (!(config.loop_loss_scale > 0) || !(config.floor_distance_sigma_m > 0) ||
      !(config.floor_normal_sigma_rad > 0) || !(config.gravity_sigma_rad > 0) ||
      !(config.anchor_sigma_m > 0) || config.max_iterations < 1 || config.num_threads < 1)
    throw std::invalid_argument("pose graph: sigmas, loss scale, iterations, threads must be > 0");
  GraphProblem graph(initial, config);
  graph.add_edges(edges);
  graph.add_floors(floors);
  graph.add_gravity(gravity, anchors.size() >= 3);
  graph.add_anchors(anchors);
  return graph.solve();
}

}  // namespace adit::slam
