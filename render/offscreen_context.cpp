#include "render/offscreen_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace hush {
namespace {

// A framebuffer with one colour renderbuffer of `samples` samples (0: plain).
struct Framebuffer {
  GLuint target = 0;
  GLuint storage = 0;

  bool Create(int width, int height, int samples) {
    glGenFramebuffers(1, &target);
    glGenRenderbuffers(1, &storage);
    glBindRenderbuffer(GL_RENDERBUFFER, storage);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, storage);
    return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE &&
           glGetError() == GL_NO_ERROR;
  }

  void Destroy() {
    if (target != 0) glDeleteFramebuffers(1, &target);
    if (storage != 0) glDeleteRenderbuffers(1, &storage);
    target = storage = 0;
  }
};

}  // namespace

struct OffscreenContext::Impl {
  int width = 0;
  int height = 0;
  int samples = 1;
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's own colour buffer (unused for drawing)
  Framebuffer plain;
  Framebuffer multisampled;  // target 0 when samples == 1
  Framebuffer background;
  bool reading_multisampled = false;
  cv::Mat bgra;  // read-back staging

  void Bind() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                               std::to_string(height) + " buffer");
    }
  }

  void CreateFramebuffers() {
    if (!plain.Create(width, height, 0) || !background.Create(width, height, 0)) {
      plain.Destroy();
      background.Destroy();
      throw std::runtime_error("OSMesa refused a " + std::to_string(width) + "x" +
                               std::to_string(height) + " framebuffer");
    }
    if (samples > 1 && !multisampled.Create(width, height, samples)) {
      multisampled.Destroy();
      samples = 1;
    }
  }
};

OffscreenContext::OffscreenContext(int width, int height, int samples)
    : impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > 8192 || height > 8192) {
    throw std::invalid_argument("OffscreenContext: frame size " + std::to_string(width) + "x" +
                                std::to_string(height) + " outside 1..8192 px");
  }
  if (samples < 1 || samples > 16) {
    throw std::invalid_argument("OffscreenContext: samples " + std::to_string(samples) +
                                " outside 1..16");
  }
  impl_->width = width;
  impl_->height = height;
  impl_->samples = samples;
  impl_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_BGRA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            0};
  impl_->context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (impl_->context == nullptr) throw std::runtime_error("OSMesaCreateContextAttribs failed");
  try {
    impl_->Bind();
    impl_->CreateFramebuffers();
  } catch (...) {
    OSMesaDestroyContext(impl_->context);
    throw;
  }
}

OffscreenContext::~OffscreenContext() {
  if (impl_ == nullptr || impl_->context == nullptr) return;
  impl_->Bind();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  impl_->plain.Destroy();
  impl_->multisampled.Destroy();
  impl_->background.Destroy();
  OSMesaDestroyContext(impl_->context);
}

int OffscreenContext::width() const { return impl_->width; }
int OffscreenContext::height() const { return impl_->height; }
int OffscreenContext::samples() const { return impl_->samples; }

void OffscreenContext::Begin(Sampling sampling) {
  impl_->Bind();
  impl_->reading_multisampled = sampling == Sampling::kMultisampled && impl_->samples > 1;
  glBindFramebuffer(GL_FRAMEBUFFER,
                    impl_->reading_multisampled ? impl_->multisampled.target : impl_->plain.target);
  glViewport(0, 0, impl_->width, impl_->height);
}

void OffscreenContext::StoreBackground(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.cols != impl_->width || bgr.rows != impl_->height) {
    throw std::invalid_argument("OffscreenContext::StoreBackground: not an 8-bit BGR image of " +
                                std::to_string(impl_->width) + "x" + std::to_string(impl_->height) +
                                " px");
  }
  impl_->Bind();
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->background.target);
  glViewport(0, 0, impl_->width, impl_->height);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(bgr.step / 3));
  // Image row r to window row r.
  glWindowPos2i(0, 0);
  glDisable(GL_BLEND);
  glDrawPixels(impl_->width, impl_->height, GL_BGR, GL_UNSIGNED_BYTE, bgr.data);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->plain.target);
  impl_->reading_multisampled = false;
}

void OffscreenContext::DrawBackground() {
  const int w = impl_->width, h = impl_->height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->background.target);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, impl_->plain.target);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->plain.target);
}

void OffscreenContext::ReadBgr(cv::Mat& bgr) {
  const int w = impl_->width, h = impl_->height;
  // Resolve the samples into the plain framebuffer, then read that.
  if (impl_->reading_multisampled) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->multisampled.target);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, impl_->plain.target);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->plain.target);
  // BGRA is the rasterizer's own layout: a plain copy, then one SIMD pass to BGR.
  impl_->bgra.create(h, w, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_BGRA, GL_UNSIGNED_BYTE, impl_->bgra.data);
  cv::cvtColor(impl_->bgra, bgr, cv::COLOR_BGRA2BGR);
  const GLuint drawing =
      impl_->reading_multisampled ? impl_->multisampled.target : impl_->plain.target;
  glBindFramebuffer(GL_FRAMEBUFFER, drawing);
}

}  // namespace hush
