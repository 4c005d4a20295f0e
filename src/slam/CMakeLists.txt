# SLAM front end, part 1: LiDAR(-inertial) odometry with deskewing and degeneracy handling.
# Part 2: keyframes, loop closure, the pose graph (Ceres) and map building.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Ceres REQUIRED)
adit_component(slam PUBLIC_LIBS adit_registration adit_io Eigen3::Eigen
               PRIVATE_LIBS nlohmann_json::nlohmann_json Ceres::ceres)
