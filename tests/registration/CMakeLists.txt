adit_test_dir(registration adit_registration)
# test_fpfh_pcl.cpp compares compute_fpfh with PCL's FPFHEstimationOMP.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features)
target_include_directories(test_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(test_registration PRIVATE ${PCL_LIBRARIES})
