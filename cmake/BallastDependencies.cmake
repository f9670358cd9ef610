# Third-party packages, all from Debian: Eigen, yaml-cpp, Open MPI, HDF5 (Open MPI build),
# METIS and GoogleTest. scripts in .ci/ and README install them with apt-get.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
# Snapshots (io/ only): the C API of Debian's Open MPI build; its headers include mpi.h.
# FindHDF5 test-compiles a C program for the C component, so C is enabled for that alone.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
if(BALLAST_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
