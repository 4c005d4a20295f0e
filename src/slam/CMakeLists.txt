# SLAM front end, part 1: LiDAR(-inertial) odometry with deskewing and degeneracy handling.
find_package(nlohmann_json 3.11 REQUIRED)
adit_component(slam PUBLIC_LIBS adit_registration adit_io Eigen3::Eigen
               PRIVATE_LIBS nlohmann_json::nlohmann_json)
