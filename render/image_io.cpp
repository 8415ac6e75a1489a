#include "render/image_io.h"

#include <vtkCommand.h>
#include <vtkErrorCode.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkType.h>

#include <cstdio>  // before jpeglib.h, which uses FILE

#include <jpeglib.h>
#include <png.h>

#include <csetjmp>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <system_error>

namespace drumseg::render {

Image::Image(int width_, int height_, int channels_, std::uint8_t fill)
    : width(width_), height(height_), channels(channels_) {
  if (width_ < 0 || height_ < 0 || channels_ < 1 || channels_ > 4) {
    throw std::invalid_argument("Image: width " + std::to_string(width_) + ", height " +
                                std::to_string(height_) + ", channels " +
                                std::to_string(channels_) +
                                " (need width, height >= 0 and channels in 1-4)");
  }
  pixels.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) *
                    static_cast<std::size_t>(channels_),
                fill);
}

namespace {

// Collects VTK error and warning messages of one reader or writer instead of letting them go to
// VTK's output window (stderr): an object with an ErrorEvent observer does not print.
class MessageCollector : public vtkCommand {
 public:
  static MessageCollector* New() { return new MessageCollector; }
  void Execute(vtkObject*, unsigned long event, void* callData) override {
    std::string text = callData ? static_cast<const char*>(callData) : "";
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    // VTK prefixes "ERROR: In <source file>, line N\n<class> (<address>): "; keep the last line.
    if (auto nl = text.rfind('\n'); nl != std::string::npos) text = text.substr(nl + 1);
    if (auto colon = text.find("): "); colon != std::string::npos) text = text.substr(colon + 3);
    (event == vtkCommand::ErrorEvent ? errors : warnings).push_back(text);
  }
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

std::string joined(const std::vector<std::string>& messages) {
  std::string out;
  for (const auto& m : messages) out += (out.empty() ? "" : "; ") + m;
  return out;
}

const std::string kPngSignature("\x89PNG\r\n\x1a\n", 8);

std::string fileContents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw ImageError(path, "read error");
  return data;
}

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0xFFFFFFFFu) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return crc;
}

std::uint32_t bigEndian32(const std::string& bytes, std::size_t at) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
  return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) |
         std::uint32_t{b[3]};
}

// Walks the PNG chunks (length, type, data, CRC) up to IEND; returns what is wrong, or "".
// idatBytes: the compressed image data's total size.
std::string pngStructureProblem(const std::string& file, std::uint64_t& idatBytes) {
  idatBytes = 0;
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  auto be32 = [&](std::size_t at) { return bigEndian32(file, at); };
  std::size_t at = kPngSignature.size();
  bool sawHeader = false, sawData = false;
  while (true) {
    if (at + 8 > file.size()) return "truncated after " + std::to_string(at) + " bytes (no IEND)";
    const std::uint32_t length = be32(at);
    const std::string type = file.substr(at + 4, 4);
    if (at + 12 + std::size_t{length} > file.size()) {
      return "truncated inside the " + type + " chunk at byte " + std::to_string(at);
    }
    const std::uint32_t stored = be32(at + 8 + length);
    if ((crc32(bytes + at + 4, 4 + std::size_t{length}) ^ 0xFFFFFFFFu) != stored) {
      return "CRC mismatch in the " + type + " chunk at byte " + std::to_string(at);
    }
    if (!sawHeader && type != "IHDR") return "first chunk is " + type + ", not IHDR";
    if (!sawHeader && length != 13) {
      return "IHDR chunk of " + std::to_string(length) + " bytes, expected 13";
    }
    sawHeader = true;
    if (type == "IHDR" && (be32(at + 8) == 0 || be32(at + 12) == 0)) {
      return "zero width or height in IHDR (empty image)";
    }
    if (type == "IDAT") {
      sawData = true;
      idatBytes += length;
    }
    if (type == "IEND") return sawData ? "" : "no IDAT chunk (no pixel data)";
    at += 12 + std::size_t{length};
  }
}


struct Size {
  std::uint64_t width = 0, height = 0;
};

// What the IHDR declares cannot come out of the IDAT data: deflate expands at most 1032 times
// (a 258-byte match in 2 bits), so a file too short for its declared size is refused before
// the pixels are allocated (libpng would find "Not enough image data" only after). Returns "" if
// it may fit. Called after libpng accepted the IHDR.
std::string pngDataTooShort(const std::string& file, std::uint64_t idatBytes) {
  const std::uint64_t width = bigEndian32(file, 16), height = bigEndian32(file, 20);
  const int bitDepth = static_cast<unsigned char>(file[24]);
  const int colourType = static_cast<unsigned char>(file[25]);
  const int samples = colourType == 0 || colourType == 3 ? 1 : colourType == 2 ? 3
                      : colourType == 4 ? 2 : colourType == 6 ? 4 : 0;
  if (samples == 0 || bitDepth < 1 || bitDepth > 16) return "";
  // At least the samples' bits (the filter bytes and Adam7's padding only add to it).
  const std::uint64_t bits = width * height * static_cast<std::uint64_t>(samples * bitDepth);
  const std::uint64_t needed = (bits + 7) / 8;
  if (idatBytes * 1032 >= needed) return "";
  return std::to_string(idatBytes) + " bytes of IDAT data cannot hold the " +
         std::to_string(width) + "x" + std::to_string(height) +
         " px the IHDR declares (at least " + std::to_string(needed) +
         " bytes of samples; deflate expands at most 1032 times)";
}

// Refuses a picture larger than the limit before anything is allocated for its pixels.
void checkPixelLimit(const std::filesystem::path& path, const char* format, Size size,
                     std::uint64_t maxPixels) {
  const std::uint64_t pixels = size.width * size.height;  // both < 2^32: no overflow
  if (pixels <= maxPixels) return;
  throw ImageError(path, std::string(format) + " of " + std::to_string(size.width) + "x" +
                             std::to_string(size.height) + " px = " + std::to_string(pixels) +
                             " pixels, over the limit of " + std::to_string(maxPixels) +
                             " pixels" + (maxPixels == kDefaultMaxPixels ? " (2^28)" : "") +
                             "; if the picture is really that large, raise the limit with "
                             "drumseg photo --max-pixels N");
}

struct JpegErrorJump {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
  char warning[JMSG_LENGTH_MAX] = "";  // the first warning (level -1), kept for the caller
};

extern "C" void jpegErrorExit(j_common_ptr info) {
  auto* e = reinterpret_cast<JpegErrorJump*>(info->err);
  (*info->err->format_message)(info, e->message);
  std::longjmp(e->jump, 1);
}

extern "C" void jpegNoMessages(j_common_ptr, int) {}

extern "C" void jpegFirstWarning(j_common_ptr info, int level) {
  auto* e = reinterpret_cast<JpegErrorJump*>(info->err);
  if (level < 0 && e->warning[0] == '\0') (*info->err->format_message)(info, e->warning);
}

// The frame size as libjpeg itself reads it from the header (VTK's reader decodes with the
// same libjpeg): our own marker walk stopped at bytes libjpeg skips, and VTK then allocated
// 10.8 GB for a 60000x60000 frame behind them. Only the header is read; libjpeg's errors jump
// back here, where no C++ object is alive. {0, 0} is never returned: a header without a frame
// is an ImageError with libjpeg's message.
Size jpegFrameSize(const std::filesystem::path& path, const std::string& file) {
  jpeg_decompress_struct info;
  JpegErrorJump err;
  info.err = jpeg_std_error(&err.manager);
  err.manager.error_exit = jpegErrorExit;
  err.manager.emit_message = jpegNoMessages;
  if (setjmp(err.jump)) {
    // A frame header read before the error still has its size checked first.
    const Size seen{info.image_width, info.image_height};
    jpeg_destroy_decompress(&info);
    if (seen.width > 0 && seen.height > 0) return seen;
    throw ImageError(path, std::string("damaged JPEG: ") + err.message);
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(file.data()), static_cast<unsigned long>(file.size()));
  jpeg_read_header(&info, TRUE);
  const Size size{info.image_width, info.image_height};
  jpeg_destroy_decompress(&info);
  return size;
}

// Decodes a PNG held in memory with libpng's simplified API: libpng's errors come back as a
// return value and image.message (the API catches its own longjmp), never through our frames.
// VTK 9.1's vtkPNGReader does not survive libpng errors (it segfaults after "Invalid IHDR data"
// or "Not enough image data").
Image decodePng(const std::filesystem::path& path, const std::string& file,
                std::uint64_t idatBytes) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  // Frees libpng's state on every way out (png_image_free is a no-op once finish_read freed it).
  const std::unique_ptr<png_image, void (*)(png_imagep)> guard(&png, png_image_free);
  if (!png_image_begin_read_from_memory(&png, file.data(), file.size())) {
    throw ImageError(path, std::string("damaged PNG: ") + png.message);
  }
  // libpng has checked the IHDR; before the pixels are allocated, the data's size.
  if (const std::string why = pngDataTooShort(file, idatBytes); !why.empty()) {
    throw ImageError(path, "damaged PNG: " + why);
  }
  const bool sixteen = (png.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  // The file's own channels, palette expanded; 16-bit files as 16-bit linear samples, which for
  // a file without gAMA (linear by the PNG default for 16 bits) are the stored values unchanged.
  png.format &= PNG_FORMAT_FLAG_ALPHA | PNG_FORMAT_FLAG_COLOR | PNG_FORMAT_FLAG_LINEAR;
  const int channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(png.format));
  if (channels < 1 || channels > 4) {
    throw ImageError(path, std::to_string(channels) + " channels per pixel, expected 1-4");
  }
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), channels);
  const auto stride = static_cast<png_int_32>(png.width) * channels;  // in samples
  bool ok = false;
  if (!sixteen) {
    ok = png_image_finish_read(&png, nullptr, image.pixels.data(), stride, nullptr) != 0;
  } else {
    std::vector<std::uint16_t> wide(image.pixels.size());
    ok = png_image_finish_read(&png, nullptr, wide.data(), stride, nullptr) != 0;
    const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
    for (std::size_t p = 0; ok && p < wide.size(); p += channels) {
      // Linear output with alpha comes premultiplied: undo it to keep the file's colours.
      const unsigned a = alpha ? wide[p + channels - 1] : 65535u;
      for (int c = 0; c < channels; ++c) {
        unsigned v = wide[p + c];
        if (alpha && c < channels - 1) v = a == 0 ? 0u : std::min(65535u, (v * 65535u + a / 2) / a);
        image.pixels[p + c] = static_cast<std::uint8_t>((v * 255u + 32767u) / 65535u);
      }
    }
  }
  if (!ok) throw ImageError(path, std::string("damaged PNG: ") + png.message);
  return image;
}

// Decodes a JPEG held in memory with libjpeg (the same library VTK's reader wraps, which
// leaked its buffers on a damaged file, found by fuzz_jpeg). Gray stays one channel, colour
// comes out as RGB. libjpeg's errors jump back here; everything with a destructor is made
// before the jump point, so none is skipped. A warning (a truncated file, whose rest libjpeg
// fills with gray) is refused too.
Image decodeJpeg(const std::filesystem::path& path, const std::string& file) {
  jpeg_decompress_struct info;
  JpegErrorJump err;
  Image image;
  std::vector<JSAMPROW> rows;
  info.err = jpeg_std_error(&err.manager);
  err.manager.error_exit = jpegErrorExit;
  err.manager.emit_message = jpegFirstWarning;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&info);
    throw ImageError(path, std::string("damaged JPEG: ") + err.message);
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(file.data()), static_cast<unsigned long>(file.size()));
  jpeg_read_header(&info, TRUE);
  if (info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK) {
    jpeg_destroy_decompress(&info);
    throw ImageError(path, "a CMYK JPEG; save the photo as RGB or gray");
  }
  info.out_color_space = info.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&info);
  image = Image(static_cast<int>(info.output_width), static_cast<int>(info.output_height), info.output_components);
  rows.resize(info.output_height);
  for (JDIMENSION y = 0; y < info.output_height; ++y) rows[y] = image.at(0, static_cast<int>(y));
  while (info.output_scanline < info.output_height) {
    jpeg_read_scanlines(&info, rows.data() + info.output_scanline, info.output_height - info.output_scanline);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  if (err.warning[0] != '\0') throw ImageError(path, std::string("damaged JPEG: ") + err.warning);
  return image;
}

}  // namespace

Image readImage(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ImageError(path, "no such file");
  if (!std::filesystem::is_regular_file(path, ec)) throw ImageError(path, "not a regular file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw ImageError(path, "cannot open the file for reading");
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw ImageError(path, "cannot get the file size: " + ec.message());
  if (bytes == 0) throw ImageError(path, "empty file (0 bytes), no image in it");

  const std::string contents = fileContents(path);
  if (contents.compare(0, kPngSignature.size(), kPngSignature) == 0) {
    // The chunk walk gives clearer messages for a truncated or corrupted file than libpng's.
    std::uint64_t idatBytes = 0;
    if (const std::string why = pngStructureProblem(contents, idatBytes); !why.empty()) {
      throw ImageError(path, "damaged PNG: " + why);
    }
    // IHDR is the first chunk (checked above): width at byte 16, height at byte 20.
    checkPixelLimit(path, "PNG", {bigEndian32(contents, 16), bigEndian32(contents, 20)},
                    options.maxPixels);
    return decodePng(path, contents, idatBytes);
  }
  if (contents.size() >= 3 && static_cast<unsigned char>(contents[0]) == 0xFF &&
      static_cast<unsigned char>(contents[1]) == 0xD8 &&
      static_cast<unsigned char>(contents[2]) == 0xFF) {
    checkPixelLimit(path, "JPEG", jpegFrameSize(path, contents), options.maxPixels);
    return decodeJpeg(path, contents);
  }
  throw ImageError(path, "not an image: neither PNG nor JPEG (" + std::to_string(bytes) +
                             " bytes, no PNG or JPEG signature at the start)");
}

Image enlarged(const Image& in, int minWidth_px) {
  const int k = std::max(1, minWidth_px / std::max(1, in.width));
  if (k == 1) return in;
  Image out(in.width * k, in.height * k, in.channels);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < in.channels; ++c)
        out.pixels[out.index(x, y) + c] = in.pixels[in.index(x / k, y / k) + c];
  return out;
}

void writePng(const Image& image, const std::filesystem::path& path) {
  if (image.channels < 1 || image.channels > 4) {
    throw ImageError(path, "cannot write " + std::to_string(image.channels) +
                               " channels per pixel, expected 1-4");
  }
  if (image.width <= 0 || image.height <= 0) {
    throw ImageError(path, "cannot write an empty image (" + std::to_string(image.width) + "x" +
                               std::to_string(image.height) + ")");
  }
  const std::size_t expected = static_cast<std::size_t>(image.width) *
                               static_cast<std::size_t>(image.height) *
                               static_cast<std::size_t>(image.channels);
  if (image.pixels.size() != expected) {
    throw ImageError(path, "pixel buffer holds " + std::to_string(image.pixels.size()) +
                               " bytes, expected width*height*channels = " +
                               std::to_string(expected));
  }

  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, image.channels);
  auto* dst = static_cast<std::uint8_t*>(data->GetScalarPointer());
  const std::size_t rowBytes = static_cast<std::size_t>(image.width) * image.channels;
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(dst + static_cast<std::size_t>(image.height - 1 - y) * rowBytes, image.at(0, y),
                rowBytes);
  }

  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::error_code ec;
  {
    // VTK 9.1's PNG writer leaks libpng structs when it cannot open its file: check first.
    std::ofstream probe(tmp, std::ios::binary | std::ios::trunc);
    if (!probe) {
      throw ImageError(path, "cannot write PNG: cannot open '" + tmp.string() +
                                 "' for writing (does the folder exist?)");
    }
  }
  vtkNew<MessageCollector> messages;
  vtkNew<vtkPNGWriter> writer;
  writer->AddObserver(vtkCommand::ErrorEvent, messages);
  writer->SetInputData(data);
  writer->SetFileName(tmp.string().c_str());
  writer->Write();
  if (!messages->errors.empty() || writer->GetErrorCode() != vtkErrorCode::NoError) {
    std::filesystem::remove(tmp, ec);
    std::string why = joined(messages->errors);
    if (why.empty()) why = "VTK error code " + std::to_string(writer->GetErrorCode());
    throw ImageError(path, "cannot write PNG: " + why);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw ImageError(path, "cannot rename '" + tmp.string() + "' into place: " + ec.message());
  }
}

}  // namespace drumseg::render
