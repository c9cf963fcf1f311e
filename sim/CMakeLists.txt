add_library(hush_sim
  input_error.cpp
  yaml_document.cpp
  world_file.cpp
  geometry.cpp
  physics_world.cpp
  waypoint_controller.cpp
  line_of_sight.cpp
  link_model.cpp
  episode_record.cpp
  epoch.cpp
  setting_text.cpp)
target_include_directories(hush_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# Box2D stays PRIVATE: no public sim header exposes its types.
target_link_libraries(hush_sim PUBLIC hush_base PRIVATE yaml-cpp box2d::box2d)
