# Registration engine: downsampling, normals, FPFH, feature matching (first half) and
# RANSAC, ICP, the global pipeline (second half). Public headers see Eigen only; PCL and
# FLANN stay private to a few .cpp files.

# PCL's optional pcl_2d -> VTK dependency would put all of VTK into PCL_LIBRARIES (and
# fails to configure without MPI for C): keep VTK out.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common features)
find_package(flann REQUIRED NO_MODULE)  # Debian libflann-dev; its headers need lz4
find_package(TBB REQUIRED)               # Debian libtbb-dev: parallel_chunks' workers

adit_component(registration
  PUBLIC_LIBS adit_io Eigen3::Eigen
  PRIVATE_LIBS ${PCL_LIBRARIES} flann::flann_cpp lz4 TBB::tbb)
target_include_directories(adit_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# RANSAC's inlier count is its inner loop: let -O2 vectorise it (the default "very cheap"
# model refuses a loop of unknown length).
set_source_files_properties(registration/ransac.cpp PROPERTIES COMPILE_OPTIONS "-fvect-cost-model=dynamic")
