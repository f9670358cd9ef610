# Third-party packages, all from Debian: Eigen, yaml-cpp, Open MPI, HDF5 (Open MPI build),
# METIS and GoogleTest. scripts in .ci/ and README install them with apt-get.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
if(BALLAST_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
