#pragma once
// Image<T>: a dense, row-major 2D array of pixels. Row 0 is the top row of the picture.
// Pixel values are linear Rec.709 (never sRGB-encoded) unless a function says otherwise.

#include <cstddef>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <stdexcept>
#include <vector>

namespace arlight {

template <class T>
class Image {
  public:
    Image() = default;
    /// An image of width x height pixels, each set to `fill`.
    Image(int width, int height, const T& fill = T{}) : mWidth(width), mHeight(height) {
        if (width < 0 || height < 0) throw std::invalid_argument("Image: negative size");
        mPixels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
    }

    /// Width in pixels.
    int width() const { return mWidth; }
    /// Height in pixels.
    int height() const { return mHeight; }
    /// True when the image holds no pixel.
    bool empty() const { return mPixels.empty(); }
    /// Number of pixels.
    std::size_t size() const { return mPixels.size(); }

    /// Pixel at column x, row y (row 0 at the top); no bounds check.
    T& at(int x, int y) { return mPixels[index(x, y)]; }
    /// Pixel at column x, row y (row 0 at the top); no bounds check.
    const T& at(int x, int y) const { return mPixels[index(x, y)]; }

    /// Contiguous pixel storage, row-major.
    T* data() { return mPixels.data(); }
    /// Contiguous pixel storage, row-major.
    const T* data() const { return mPixels.data(); }
    /// Pixel storage as a vector.
    std::vector<T>& pixels() { return mPixels; }
    /// Pixel storage as a vector.
    const std::vector<T>& pixels() const { return mPixels; }

  private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(mWidth) + static_cast<std::size_t>(x);
    }
    int mWidth = 0;
    int mHeight = 0;
    std::vector<T> mPixels;
};

/// Linear RGB image, float per channel.
using ImageRGB = Image<glm::vec3>;
/// Linear RGBA image, float per channel; alpha is coverage (not premultiplied unless stated).
using ImageRGBA = Image<glm::vec4>;

/// The colour of an RGBA image without its alpha.
inline ImageRGB toRgb(const ImageRGBA& rgba) {
    ImageRGB img(rgba.width(), rgba.height());
    for (std::size_t i = 0; i < rgba.size(); ++i) img.data()[i] = glm::vec3(rgba.data()[i]);
    return img;
}

}  // namespace arlight
