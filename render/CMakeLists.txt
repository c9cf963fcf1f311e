# hush_render: offscreen frames (OSMesa), videos (OpenCV, FFmpeg's libavformat to put the MP4
# index first), heatmaps and plots (PLplot).
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(AVFORMAT REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)

add_library(hush_render
  colour.cpp
  output_file.cpp
  offscreen_context.cpp
  text.cpp
  internal/gl_canvas.cpp
  internal/map_layers.cpp
  internal/mp4_faststart.cpp
  scene.cpp
  video.cpp
  heatmap.cpp
  plot.cpp)
target_include_directories(hush_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# PUBLIC: frames are cv::Mat in the headers, and CellGrid (hush_abstraction) names the cells.
target_link_libraries(hush_render
  PUBLIC hush_sim hush_abstraction ${OpenCV_LIBS}
  PRIVATE PkgConfig::OSMESA PkgConfig::PLPLOT PkgConfig::AVFORMAT spdlog::spdlog)
target_compile_definitions(hush_render PRIVATE
  HUSH_FONT_REGULAR="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
  HUSH_FONT_BOLD="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
