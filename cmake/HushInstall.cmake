# The installed package: `cmake --install BUILD --prefix P` puts
#   P/lib/libhush_*.a, the libraries of HUSH_INSTALLED_LIBRARIES;
#   P/include/hush/<folder>/*.h, every header of their folders, under the
#     include paths of the source tree ("api/hush.h", "planning/internal/...");
#   P/lib/cmake/hush/, hushConfig.cmake (+ ConfigVersion, SameMajorVersion)
#     with the targets hush::hush (the whole public API: the evaluation API,
#     the renderer and the studies, e.g. the main job) and hush::<module>;
#   P/bin/hush, and the shipped worlds in P/share/hush/worlds.
# A consumer writes find_package(hush 0.1 REQUIRED) and links hush::hush
# (tests/consumer/, docs/api.md).
#
# To install another library: add it to HUSH_INSTALLED_LIBRARIES (its folder's
# headers come with it; its include directory is $<BUILD_INTERFACE:...> as in
# api/CMakeLists.txt), and give each imported target it links, PUBLIC or
# PRIVATE (a static library's private links are the consumer's too), a
# find_dependency in cmake/hushConfig.cmake.in.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Each is exported as hush::<name without "hush_">, e.g. hush_api as hush::api.
set(HUSH_INSTALLED_LIBRARIES hush_base hush_cluster hush_planning hush_sim hush_abstraction
                             hush_api hush_render hush_study)

set(HUSH_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/hush)
set(HUSH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hush)

# hush::hush: an INTERFACE target bringing every installed library.
add_library(hush_package INTERFACE)
set_target_properties(hush_package PROPERTIES EXPORT_NAME hush)
target_link_libraries(hush_package INTERFACE ${HUSH_INSTALLED_LIBRARIES})
add_library(hush::hush ALIAS hush_package)

foreach(library IN LISTS HUSH_INSTALLED_LIBRARIES)
  string(REGEX REPLACE "^hush_" "" component ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${component})
  # The headers are C++20 (std::span, <numbers>): so are their users.
  target_compile_features(${library} INTERFACE cxx_std_20)
  add_library(hush::${component} ALIAS ${library})
  # The headers of the folder whose CMakeLists.txt made the library, at the
  # same path below the include directory as below the source tree.
  get_target_property(folder ${library} SOURCE_DIR)
  file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${folder})
  install(DIRECTORY ${folder}/ DESTINATION ${HUSH_INSTALL_INCLUDEDIR}/${relative}
          FILES_MATCHING PATTERN "*.h")
endforeach()

install(TARGETS ${HUSH_INSTALLED_LIBRARIES} hush_package EXPORT hushTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${HUSH_INSTALL_INCLUDEDIR})
install(EXPORT hushTargets NAMESPACE hush:: DESTINATION ${HUSH_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hushConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/hushConfig.cmake
                              INSTALL_DESTINATION ${HUSH_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hushConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hushConfig.cmake ${PROJECT_BINARY_DIR}/hushConfigVersion.cmake
        DESTINATION ${HUSH_INSTALL_CMAKEDIR})

install(TARGETS hush RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hush/worlds)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sweeps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hush/sweeps)
# The MPI ranks (cluster/cluster.h): ConnectMpi looks for the module in
# ../lib/hush/ from the hush binary.
if(TARGET hush_mpi)
  install(TARGETS hush_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hush)
endif()
