// 8-bit raster images and their files: PNG in through libpng's simplified API, JPEG in through
// VTK's reader (no GL context needed), PNG out through VTK. Row 0 is the TOP row, as in the
// file; VTK's bottom-up order stays inside image_io.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace drumseg::render {

// Interleaved 8-bit pixels, row-major, top row first: the value of channel c at column x, row y
// is pixels[(y * width + x) * channels + c]. channels is 1 (gray), 2 (gray + alpha), 3 (RGB) or
// 4 (RGBA).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;

  Image() = default;
  // A width x height image of `channels` channels, every byte set to `fill`.
  Image(int width, int height, int channels, std::uint8_t fill = 0);

  bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  std::size_t index(int x, int y) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
            static_cast<std::size_t>(x)) * static_cast<std::size_t>(channels);
  }
  std::uint8_t* at(int x, int y) { return pixels.data() + index(x, y); }
  const std::uint8_t* at(int x, int y) const { return pixels.data() + index(x, y); }
};

// A file that cannot be read or written as an image. what() names the path and the reason.
class ImageError : public std::runtime_error {
 public:
  ImageError(const std::filesystem::path& path, const std::string& reason)
      : std::runtime_error("image '" + path.string() + "': " + reason), path_(path) {}
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The most pixels readImage decodes unless told otherwise: 2^28 (16384 x 16384), 768 MiB as RGB.
inline constexpr std::uint64_t kDefaultMaxPixels = std::uint64_t{1} << 28;

struct ReadOptions {
  // Width x height read from the PNG IHDR / JPEG SOFn header is checked against this before any
  // pixel is decoded or allocated.
  std::uint64_t maxPixels = kDefaultMaxPixels;
};

// Reads a PNG or JPEG (the format from the file's contents, not its name). 16-bit PNG samples are
// scaled to 8 bits ((v * 255 + 32767) / 65535); palette and tRNS PNGs are expanded to RGB(A); the
// file's channel count is kept (1-4). Throws ImageError when the file is missing or unreadable,
// is not a PNG/JPEG, is damaged, has no pixels, or holds more than options.maxPixels pixels.
Image readImage(const std::filesystem::path& path, const ReadOptions& options = {});

// Pixel replication by the whole factor that makes `in` at least minWidth_px wide (itself when
// it already is): a picture analysed at the paper's scale (5.76 px/mm, a few hundred pixels for
// a small drum) made readable in a figure set, every pixel kept.
Image enlarged(const Image& in, int minWidth_px);

// Writes a PNG atomically: to "<path>.tmp" first, then renamed over `path`, so a reader never
// sees a half-written file. Throws ImageError for an empty or inconsistent image (pixels.size()
// != width * height * channels, channels outside 1-4) or a failed write.
void writePng(const Image& image, const std::filesystem::path& path);

}  // namespace drumseg::render
