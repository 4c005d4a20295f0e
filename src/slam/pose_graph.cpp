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

PoseGraphResult optimize_pose_graph(const std::vector<Eigen::Isometry3d>& initial,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<FloorConstraint>& floors,
                                    const std::vector<GravityPrior>& gravity,
                                    const std::vector<AnchorPoint>& anchors,
                                    const PoseGraphConfig& config) {
  const std::size_t n = initial.size();
  const auto check = [n](std::size_t i, const char* what) {
    if (i >= n)
      throw std::invalid_argument(std::string("pose graph: ") + what + " names node " +
                                  std::to_string(i) + " of " + std::to_string(n));
  };
  if (!(config.loop_loss_scale > 0) || !(config.floor_distance_sigma_m > 0) ||
      !(config.floor_normal_sigma_rad > 0) || !(config.gravity_sigma_rad > 0) ||
      !(config.anchor_sigma_m > 0) || config.max_iterations < 1 || config.num_threads < 1)
    throw std::invalid_argument("pose graph: sigmas, loss scale, iterations, threads must be > 0");
  std::vector<double> q(4 * n), t(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!initial[i].matrix().allFinite())
      throw std::invalid_argument("pose graph: initial pose " + std::to_string(i) + " not finite");
    Eigen::Map<Eigen::Quaterniond> qi(&q[4 * i]);
    Eigen::Map<Eigen::Vector3d> ti(&t[3 * i]);
    qi = Eigen::Quaterniond(initial[i].rotation());
    ti = initial[i].translation();
  }
  ceres::Problem problem;
  auto* manifold = new ceres::EigenQuaternionManifold;  // owned by the problem
  for (std::size_t i = 0; i < n; ++i) {
    problem.AddParameterBlock(&q[4 * i], 4, manifold);
    problem.AddParameterBlock(&t[3 * i], 3);
  }
  std::vector<ceres::ResidualBlockId> odo, loop, floor, grav, anch;
  std::vector<ceres::LossFunctionWrapper*> loop_losses;  // owned by the problem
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
      loop_losses.push_back(new ceres::LossFunctionWrapper(
          new ceres::CauchyLoss(config.loop_loss_scale * kGraduation[0]), ceres::TAKE_OWNERSHIP));
      loss = loop_losses.back();
    }
    const auto id = problem.AddResidualBlock(cost, loss, &q[4 * e.from], &t[3 * e.from],
                                             &q[4 * e.to], &t[3 * e.to]);
    (e.robust ? loop : odo).push_back(id);
  }
  for (const auto& f : floors) {
    check(f.a, "a floor constraint");
    check(f.b, "a floor constraint");
    auto* cost = new ceres::AutoDiffCostFunction<FloorCost, 4, 4, 3, 4, 3>(new FloorCost{
        f.plane_a, f.plane_b, config.floor_normal_sigma_rad, config.floor_distance_sigma_m});
    floor.push_back(problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), &q[4 * f.a],
                                             &t[3 * f.a], &q[4 * f.b], &t[3 * f.b]));
  }
  Eigen::Vector3d up_world = Eigen::Vector3d::UnitZ();
  if (!gravity.empty()) {
    up_world = gravity.front().up_in_world.normalized();
    problem.AddParameterBlock(up_world.data(), 3, new ceres::SphereManifold<3>);
  }
  for (const auto& g : gravity) {
    check(g.node, "a gravity prior");
    if (!g.up_in_node.allFinite() || !(g.up_in_node.norm() > 0))
      throw std::invalid_argument("pose graph: gravity prior with a zero or non-finite up");
    auto* cost = new ceres::AutoDiffCostFunction<GravityCost, 3, 4, 3>(
        new GravityCost{g.up_in_node.normalized(), config.gravity_sigma_rad});
    grav.push_back(
        problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), &q[4 * g.node], up_world.data()));
  }
  if (!gravity.empty() && anchors.size() >= 3) problem.SetParameterBlockConstant(up_world.data());
  for (const auto& a : anchors) {
    check(a.node, "an anchor");
    auto* cost = new ceres::AutoDiffCostFunction<AnchorCost, 3, 4, 3>(
        new AnchorCost{a.point_in_node, a.world, config.anchor_sigma_m});
    anch.push_back(
        problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), &q[4 * a.node], &t[3 * a.node]));
  }
  if (n > 0 && anchors.size() < 3) {
    problem.SetParameterBlockConstant(&q[0]);
    problem.SetParameterBlockConstant(&t[0]);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = config.max_iterations;
  options.num_threads = config.num_threads;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  PoseGraphResult r;
  if (n > 0 && problem.NumResidualBlocks() > 0) {
    // Graduated robustness: a loop far from the drifted odometry starts hundreds of sigmas
    // off, where a Cauchy loss of a few sigmas would ignore it; the scale shrinks in stages
    // so consistent loops pull the graph in first and an inconsistent one is left out.
    double initial_cost = -1;
    int iterations = 0;
    for (double g : kGraduation) {
      for (auto* w : loop_losses)
        w->Reset(new ceres::CauchyLoss(config.loop_loss_scale * g), ceres::TAKE_OWNERSHIP);
      ceres::Solve(options, &problem, &summary);
      if (initial_cost < 0) initial_cost = summary.initial_cost;
      iterations += static_cast<int>(summary.iterations.size());
      if (loop_losses.empty()) break;
    }
    r.initial_cost = initial_cost;
    r.final_cost = summary.final_cost;
    r.iterations = iterations;
    r.converged = summary.termination_type == ceres::CONVERGENCE;
    r.message = summary.BriefReport();
    r.odometry_rms = rms(problem, odo, 6);
    r.loop_rms = rms(problem, loop, 6);
    r.floor_rms = rms(problem, floor, 4);
    r.gravity_rms = rms(problem, grav, 3);
    r.anchor_rms = rms(problem, anch, 3);
    r.up_world = up_world.normalized();
  } else {
    r.converged = true;
    r.message = "nothing to optimize";
  }
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Map<const Eigen::Quaterniond>(&q[4 * i]).normalized().toRotationMatrix();
    T.translation() = Eigen::Map<const Eigen::Vector3d>(&t[3 * i]);
    r.T_world_node.push_back(T);
  }
  return r;
}

}  // namespace adit::slam
