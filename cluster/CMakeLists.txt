# hush_cluster: ranks and messages (cluster.h), in-process or over MPI.
add_library(hush_cluster cluster.cpp work_queue.cpp)
target_include_directories(hush_cluster PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hush_cluster PUBLIC Threads::Threads PRIVATE ${CMAKE_DL_LIBS})
# Where an installed hush finds libhush_mpi.so: <prefix>/<libdir>/hush, the
# binary being in <prefix>/bin (cmake/HushInstall.cmake).
include(GNUInstallDirs)
target_compile_definitions(hush_cluster PRIVATE HUSH_MPI_MODULE_DIR="${CMAKE_INSTALL_LIBDIR}/hush")

# libhush_mpi.so, the MPI ranks: a module loaded at run time (ConnectMpi), so
# that the hush binary runs without MPI installed. Built beside the hush
# binary when MPI is found.
# The C API only: MPI_CXX_SKIP_MPICXX keeps the deprecated C++ bindings out.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(hush_mpi MODULE mpi_module.cpp)
  target_include_directories(hush_mpi PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(hush_mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(hush_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
  set(HUSH_HAVE_MPI ON PARENT_SCOPE)
  # How tests launch ranks: two on any machine (--oversubscribe), as root too
  # (CI containers), and without Open MPI's single-copy shared memory, which
  # containers that forbid ptrace refuse.
  set(HUSH_MPIEXEC_FLAGS --oversubscribe PARENT_SCOPE)
  set(HUSH_MPI_ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMPI_MCA_rmaps_base_oversubscribe=1"
      PARENT_SCOPE)
else()
  message(STATUS "MPI not found: hush sweep runs on one machine only (no libhush_mpi.so)")
  set(HUSH_HAVE_MPI OFF PARENT_SCOPE)
endif()
