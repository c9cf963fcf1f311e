add_library(hush_abstraction grid_abstraction.cpp world_settings.cpp cell_grid.cpp
            cell_classification.cpp slip_calibration.cpp physics_slip.cpp calibration_cache.cpp
            link_model.cpp grid_link.cpp closed_loop.cpp world_closed_loop.cpp physics_warnings.cpp)
target_include_directories(hush_abstraction PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hush_abstraction PUBLIC hush_planning hush_sim)
target_link_libraries(hush_abstraction PRIVATE spdlog::spdlog)
# The cache keys name hush's version and source commit; only that file sees them.
set_source_files_properties(calibration_cache.cpp PROPERTIES COMPILE_DEFINITIONS
                            "HUSH_VERSION=\"${PROJECT_VERSION}\";HUSH_COMMIT=\"${HUSH_COMMIT}\"")
