#pragma once
// Ceres residuals of the pose graph (pose_graph.hpp): nodes are a unit quaternion
// (x, y, z, w) and a translation, T_world_node.

#include <Eigen/Geometry>

#include "adit/registration/information.hpp"

namespace adit::slam::pose_graph_costs {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

struct EdgeCost {
  Eigen::Quaterniond q_meas;
  Eigen::Vector3d t_meas;
  registration::Matrix6d sqrt_info;  ///< L^T with information = L L^T
  template <typename T>
  bool operator()(const T* qa, const T* ta, const T* qb, const T* tb, T* out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Qa(qa), Qb(qb);
    const Eigen::Map<const Vec3<T>> Ta(ta), Tb(tb);
    const Eigen::Quaternion<T> Qa_inv = Qa.conjugate();
    const Vec3<T> dt = Qa_inv * (Tb - Ta) - t_meas.cast<T>();
    Eigen::Quaternion<T> dq = (Qa_inv * Qb) * q_meas.conjugate().cast<T>();
    if (dq.w() < T(0)) dq.coeffs() = -dq.coeffs();
    Eigen::Matrix<T, 6, 1> e;
    e << dt, T(2) * dq.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(out);
    r = sqrt_info.cast<T>() * e;
    return true;
  }
};

struct FloorCost {
  Eigen::Vector4d pa, pb;
  double sigma_n, sigma_d;
  template <typename T>
  bool operator()(const T* qa, const T* ta, const T* qb, const T* tb, T* out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Qa(qa), Qb(qb);
    const Eigen::Map<const Vec3<T>> Ta(ta), Tb(tb);
    const Vec3<T> na = Qa * pa.head<3>().cast<T>();
    const Vec3<T> nb = Qb * pb.head<3>().cast<T>();
    const T da = T(pa[3]) - na.dot(Ta);
    const Vec3<T> foot_b = Qb * (pb.head<3>() * -pb[3]).cast<T>() + Tb;
    const Vec3<T> dn = (na - nb) / T(sigma_n);
    out[0] = dn[0];
    out[1] = dn[1];
    out[2] = dn[2];
    out[3] = (na.dot(foot_b) + da) / T(sigma_d);
    return true;
  }
};

// The world's up is a free unit vector shared by every prior (the world frame, the first
// node's frame, is not levelled): the priors make the nodes' attitudes agree with one up.
struct GravityCost {
  Eigen::Vector3d up_node;
  double sigma;
  template <typename T>
  bool operator()(const T* q, const T* up, T* out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Q(q);
    const Eigen::Map<const Vec3<T>> U(up);
    Eigen::Map<Vec3<T>> r(out);
    r = (Q * up_node.cast<T>() - U) / T(sigma);
    return true;
  }
};

struct AnchorCost {
  Eigen::Vector3d p, world;
  double sigma;
  template <typename T>
  bool operator()(const T* q, const T* t, T* out) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Q(q);
    const Eigen::Map<const Vec3<T>> Tt(t);
    Eigen::Map<Vec3<T>> r(out);
    r = (Q * p.cast<T>() + Tt - world.cast<T>()) / T(sigma);
    return true;
  }
};

}  // namespace adit::slam::pose_graph_costs
