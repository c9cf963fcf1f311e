# hush_render: offscreen frames (OSMesa), videos (FFmpeg: libavcodec's
# libx264, libavformat's MP4 muxer), heatmaps and plots (PLplot).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs freetype)

add_library(hush_render
  colour.cpp
  output_file.cpp
  offscreen_context.cpp
  text.cpp
  internal/gl_canvas.cpp
  internal/map_layers.cpp
  scene.cpp
  video.cpp
  heatmap.cpp
  plot.cpp)
target_include_directories(hush_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# PUBLIC: frames are cv::Mat in the headers, and CellGrid (hush_abstraction) names the cells.
target_link_libraries(hush_render
  PUBLIC hush_sim hush_abstraction ${OpenCV_LIBS}
  PRIVATE PkgConfig::OSMESA PkgConfig::PLPLOT PkgConfig::FFMPEG spdlog::spdlog)
target_compile_definitions(hush_render PRIVATE
  HUSH_FONT_REGULAR="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
  HUSH_FONT_BOLD="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
