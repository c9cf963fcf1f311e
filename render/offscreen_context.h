// OffscreenContext: an OpenGL context that renders into memory through
// OSMesa (Mesa's software rasterizer, llvmpipe): no X server, no window, no
// GPU. The legacy (compatibility) profile, so fixed-function drawing works.
// Framebuffers of the context's size: a plain one, (samples > 1) a
// multisampled one for anti-aliased pictures, resolved when read, and a
// stored background that frames start from at the cost of a copy.
#pragma once

#include <memory>
#include <opencv2/core.hpp>

namespace hush {

enum class Sampling { kSingle, kMultisampled };

class OffscreenContext {
 public:
  // width x height px (1..8192 each); `samples` per pixel of the
  // multisampled framebuffer (1: none, kMultisampled is then kSingle; falls
  // back to 1 when Mesa refuses more). Throws std::invalid_argument on a bad
  // size or samples outside 1..16, std::runtime_error when OSMesa cannot
  // create or bind the context or its framebuffers.
  OffscreenContext(int width, int height, int samples = 4);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const;
  int height() const;
  int samples() const;  // of the multisampled framebuffer, as in use

  // Binds the context to this thread and one of its framebuffers for
  // drawing, viewport the whole frame. Call before drawing whenever another
  // context may have been current.
  void Begin(Sampling sampling);

  // Keeps an 8-bit BGR image of the context's size (else
  // std::invalid_argument) as the background; DrawBackground copies it into
  // the plain framebuffer, which must be bound (Begin(kSingle)).
  void StoreBackground(const cv::Mat& bgr);
  void DrawBackground();

  // Copies the bound framebuffer (resolved when multisampled) into `bgr`
  // (8-bit, 3 channels, height x width; reallocated only when its size
  // differs). Image row r is window row r: draw with y = image row (see
  // internal/gl_canvas.h) and the picture comes out upright.
  void ReadBgr(cv::Mat& bgr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hush
