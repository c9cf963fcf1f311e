// TextPainter: text drawn into images with a real font (DejaVu Sans, from
// Debian's fonts-dejavu-core) through FreeType (OpenCV's freetype module),
// anti-aliased, UTF-8.
#pragma once

#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <unordered_map>

#include "render/colour.h"

namespace hush {

enum class FontWeight { kRegular, kBold };

// A text rasterized once, blended into images many times: its coverage
// (8-bit, 255 = fully covered) and how far its baseline is below the mask's top.
struct TextSprite {
  cv::Mat coverage;
  int baseline = 0;  // px from the mask's top row to the baseline
  int left = 0;      // px from the mask's left column to the text's left end
};

// Blends `colour` into an 8-bit BGR image through the sprite's coverage,
// the sprite's baseline's left end at `baseline_left`; clipped to the image.
void BlendSprite(cv::Mat& image, const TextSprite& sprite, cv::Point baseline_left, Rgb colour);

class TextPainter {
 public:
  // Loads the font. Throws std::runtime_error naming the font file and the
  // package to install when it cannot be loaded.
  explicit TextPainter(FontWeight weight = FontWeight::kRegular);
  ~TextPainter();
  TextPainter(TextPainter&&) noexcept;
  TextPainter& operator=(TextPainter&&) noexcept;

  // Draws `text` (UTF-8) into an 8-bit BGR image with the left end of its
  // baseline at `baseline_left` (px), `height` px tall (the font's em).
  void Draw(cv::Mat& image, const std::string& text, cv::Point baseline_left, int height,
            Rgb colour) const;

  // Width and height (px) of `text` drawn at `height`; `descent` gets the
  // pixels below the baseline.
  cv::Size Measure(const std::string& text, int height, int* descent = nullptr) const;

  // The largest height <= `height` (and >= `least`) at which `text` is at
  // most `width` px wide: `height` scaled down by the overflow.
  int FitHeight(const std::string& text, int height, int width, int least = 8) const;

  // `text` at `height` px as a sprite.
  TextSprite Rasterize(const std::string& text, int height) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Sprites by text and height, made on first use (by `painter`, which must
// outlive the cache); forgets everything past `capacity` entries.
class TextCache {
 public:
  explicit TextCache(const TextPainter& painter, std::size_t capacity = 1024);
  const TextSprite& Get(const std::string& text, int height);

 private:
  const TextPainter& painter_;
  std::size_t capacity_;
  std::unordered_map<std::string, TextSprite> sprites_;
};

}  // namespace hush
