#include "render/text.h"

#include <algorithm>
#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace hush {

struct TextPainter::Impl {
  cv::Ptr<cv::freetype::FreeType2> font;
};

TextPainter::TextPainter(FontWeight weight) : impl_(std::make_unique<Impl>()) {
  const char* path = weight == FontWeight::kBold ? HUSH_FONT_BOLD : HUSH_FONT_REGULAR;
  try {
    impl_->font = cv::freetype::createFreeType2();
    impl_->font->loadFontData(path, 0);
  } catch (const cv::Exception&) {
    throw std::runtime_error(std::string("cannot load the font ") + path +
                             " (install Debian's fonts-dejavu-core: scripts/install-deps.sh)");
  }
}

TextPainter::~TextPainter() = default;
TextPainter::TextPainter(TextPainter&&) noexcept = default;
TextPainter& TextPainter::operator=(TextPainter&&) noexcept = default;

void TextPainter::Draw(cv::Mat& image, const std::string& text, cv::Point baseline_left, int height,
                       Rgb colour) const {
  if (text.empty()) return;
  impl_->font->putText(image, text, baseline_left, height, cv::Scalar(colour.b, colour.g, colour.r),
                       -1, cv::LINE_AA, true);
}

cv::Size TextPainter::Measure(const std::string& text, int height, int* descent) const {
  int baseline = 0;
  const cv::Size size = impl_->font->getTextSize(text, height, -1, &baseline);
  if (descent != nullptr) *descent = baseline;
  return size;
}

int TextPainter::FitHeight(const std::string& text, int height, int width, int least) const {
  const int wide = Measure(text, height).width;
  if (wide <= width) return height;
  return std::max(least, static_cast<int>(static_cast<long long>(height) * width / wide));
}

TextSprite TextPainter::Rasterize(const std::string& text, int height) const {
  int descent = 0;
  const cv::Size size = Measure(text, height, &descent);
  // Room around the glyphs: FreeType's metrics are not tight bounds.
  const int pad = std::max(2, height / 4);
  TextSprite sprite;
  sprite.baseline = size.height + pad;
  sprite.left = pad;
  cv::Mat canvas(size.height + descent + 2 * pad, size.width + 2 * pad, CV_8UC3,
                 cv::Scalar::all(0));
  Draw(canvas, text, {sprite.left, sprite.baseline}, height, Rgb{255, 255, 255});
  cv::extractChannel(canvas, sprite.coverage, 0);
  return sprite;
}

void BlendSprite(cv::Mat& image, const TextSprite& sprite, cv::Point baseline_left, Rgb colour) {
  const cv::Rect where(baseline_left.x - sprite.left, baseline_left.y - sprite.baseline,
                       sprite.coverage.cols, sprite.coverage.rows);
  const cv::Rect inside = where & cv::Rect(0, 0, image.cols, image.rows);
  const int colours[3] = {colour.b, colour.g, colour.r};
  for (int y = inside.y; y < inside.y + inside.height; ++y) {
    const std::uint8_t* mask =
        sprite.coverage.ptr<std::uint8_t>(y - where.y) + (inside.x - where.x);
    std::uint8_t* pixel = image.ptr<std::uint8_t>(y) + 3 * inside.x;
    for (int x = 0; x < inside.width; ++x, pixel += 3) {
      const int m = mask[x];
      if (m == 0) continue;
      for (int c = 0; c < 3; ++c) {
        pixel[c] = static_cast<std::uint8_t>(pixel[c] + (colours[c] - pixel[c]) * m / 255);
      }
    }
  }
}

TextCache::TextCache(const TextPainter& painter, std::size_t capacity)
    : painter_(painter), capacity_(capacity) {}

const TextSprite& TextCache::Get(const std::string& text, int height) {
  std::string key = std::to_string(height);
  key += '|';
  key += text;
  const auto found = sprites_.find(key);
  if (found != sprites_.end()) return found->second;
  if (sprites_.size() >= capacity_) sprites_.clear();
  return sprites_.emplace(std::move(key), painter_.Rasterize(text, height)).first->second;
}

}  // namespace hush
