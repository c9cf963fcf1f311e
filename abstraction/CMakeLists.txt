add_library(hush_abstraction grid_abstraction.cpp world_settings.cpp cell_grid.cpp
            cell_classification.cpp slip_calibration.cpp
            link_model.cpp grid_link.cpp closed_loop.cpp physics_warnings.cpp)
target_include_directories(hush_abstraction PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(hush_abstraction PUBLIC hush_planning hush_sim)
