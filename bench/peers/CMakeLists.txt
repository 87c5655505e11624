# bench/peers: robicp vs Open3D vs PCL (ROBICP_BUILD_PEERS). Debian 12: libopen3d-dev 0.16, libpcl-dev 1.13.
# small_gicp joins when ROBICP_SMALL_GICP_DIR names its source tree (header-only use: its include dir).
find_package(Open3D REQUIRED)
# Debian's PCLConfig loads VTK (features -> 2d -> vtk), whose VTK::mpi target links MPI::MPI_C without
# finding MPI: define it first (robicp uses no VTK; a Debian packaging bug).
if(NOT TARGET MPI::MPI_C)
  find_package(MPI QUIET COMPONENTS C)
  if(NOT TARGET MPI::MPI_C)
    add_library(MPI::MPI_C INTERFACE IMPORTED)
  endif()
endif()
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search features registration)
find_package(OpenMP REQUIRED)

add_executable(peers main.cpp table.cpp pairs.cpp robicp_runner.cpp open3d_runner.cpp pcl_runner.cpp)
target_link_libraries(peers PRIVATE robicp robicp_datasets Open3D::Open3D ${PCL_LIBRARIES} OpenMP::OpenMP_CXX)
target_include_directories(peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(peers PRIVATE ${PCL_DEFINITIONS} ROBICP_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
target_compile_options(peers PRIVATE -Wall -Wextra)

set(ROBICP_SMALL_GICP_DIR "" CACHE PATH "small_gicp source tree: adds it to bench/peers")
if(ROBICP_SMALL_GICP_DIR)
  if(NOT EXISTS "${ROBICP_SMALL_GICP_DIR}/include/small_gicp/registration/registration.hpp")
    message(FATAL_ERROR "ROBICP_SMALL_GICP_DIR=${ROBICP_SMALL_GICP_DIR} has no include/small_gicp")
  endif()
  target_sources(peers PRIVATE small_gicp_runner.cpp)
  target_include_directories(peers SYSTEM PRIVATE "${ROBICP_SMALL_GICP_DIR}/include")
  target_compile_definitions(peers PRIVATE ROBICP_HAVE_SMALL_GICP)
endif()
