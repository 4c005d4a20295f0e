#pragma once
// Conversions between the registration types (Eigen) and PCL clouds. Internal: only the
// few .cpp files that call PCL include this (each such file costs ~40 s to compile).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>

#include "adit/registration/types.hpp"

namespace adit::registration::detail {

inline pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl(const Points& points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].getVector3fMap() = points[i];
  }
  cloud->is_dense = true;
  return cloud;
}

inline pcl::PointCloud<pcl::Normal>::Ptr to_pcl_normals(const Normals& normals) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  cloud->resize(normals.size());
  for (std::size_t i = 0; i < normals.size(); ++i) {
    (*cloud)[i].getNormalVector3fMap() = normals[i];
    (*cloud)[i].curvature = 0.f;
  }
  return cloud;
}

inline pcl::PointCloud<pcl::PointNormal>::Ptr to_pcl(const Points& points, const Normals& normals) {
  if (points.size() != normals.size()) {
    throw std::invalid_argument("to_pcl: points and normals differ in size");
  }
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].getVector3fMap() = points[i];
    (*cloud)[i].getNormalVector3fMap() = normals[i];
    (*cloud)[i].curvature = 0.f;
  }
  return cloud;
}

template <typename PointT>
Points from_pcl(const pcl::PointCloud<PointT>& cloud) {
  Points points(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) points[i] = cloud[i].getVector3fMap();
  return points;
}

}  // namespace adit::registration::detail
