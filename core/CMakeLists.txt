reefmap_add_library(core
  PUBLIC Eigen3::Eigen opencv_core opencv_imgproc OpenMP::OpenMP_CXX Threads::Threads
         Ceres::ceres reefmap_octomap)
