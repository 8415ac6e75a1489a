// render/image_io: row order against a PNG written independently of VTK, round trips, and the
// errors for missing, empty, non-image and damaged files.
#include "render/image_io.h"

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkJPEGWriter.h>
#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>

#include <unistd.h>
#include <zlib.h>

#include <array>
#include <functional>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using drumseg::render::Image;
using drumseg::render::ImageError;
using drumseg::render::ReadOptions;
using drumseg::render::readImage;
using drumseg::render::writePng;

// One scratch folder per test process, removed when the process ends.
fs::path tempDir() {
  struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("drumseg_image_io_" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

void writeBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// A 2x3 RGB PNG made with Python's zlib, not VTK: rows top to bottom are
// (255,0,0) (0,255,0) / (10,20,30) (40,50,60) / (0,0,255) (255,255,255).
const std::array<unsigned char, 81> kTinyPng = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
    0x52, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x03, 0x08, 0x02, 0x00, 0x00, 0x00, 0x36,
    0x88, 0x49, 0xd6, 0x00, 0x00, 0x00, 0x18, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8,
    0xcf, 0xc0, 0xc0, 0x00, 0xc4, 0x5c, 0x22, 0x72, 0x1a, 0x46, 0x36, 0x20, 0x36, 0x10, 0x00,
    0x00, 0x35, 0xd5, 0x06, 0xcd, 0xbc, 0x62, 0xea, 0x28, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45,
    0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

std::string pngChunk(const std::string& type, const std::string& data) {
  const std::string body = type + data;
  const auto crc = static_cast<std::uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc);
}

// A PNG whose chunks and CRCs are all valid: IHDR (width, height, bit depth, colour type), one
// IDAT holding zlib.compress(raw) (raw = filter byte + samples per row), IEND. Extra chunks
// (PLTE, tRNS) go between IHDR and IDAT.
std::string pngFile(std::uint32_t width, std::uint32_t height, int bitDepth, int colourType,
                    const std::string& raw, const std::string& extraChunks = "") {
  std::string ihdr = be32(width) + be32(height);
  ihdr += {static_cast<char>(bitDepth), static_cast<char>(colourType), 0, 0, 0};
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(size, '\0');
  compress(reinterpret_cast<Bytef*>(packed.data()), &size,
           reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()));
  packed.resize(size);
  return "\x89PNG\r\n\x1a\n" + pngChunk("IHDR", ihdr) + extraChunks + pngChunk("IDAT", packed) +
         pngChunk("IEND", "");
}

std::string tinyPngBytes() { return std::string(kTinyPng.begin(), kTinyPng.end()); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ImageError& e) {
    return e.what();
  }
  return "(no ImageError thrown)";
}

TEST(ImageIo, ReadsRowZeroAsTheTopRowOfTheFile) {
  const fs::path file = tempDir() / "tiny.png";
  writeBytes(file, tinyPngBytes());
  const Image image = readImage(file);
  ASSERT_EQ(image.width, 2);
  ASSERT_EQ(image.height, 3);
  ASSERT_EQ(image.channels, 3);
  EXPECT_EQ(image.at(0, 0)[0], 255);  // top-left red
  EXPECT_EQ(image.at(0, 0)[1], 0);
  EXPECT_EQ(image.at(1, 0)[1], 255);  // top-right green
  EXPECT_EQ(image.at(0, 1)[0], 10);
  EXPECT_EQ(image.at(1, 1)[2], 60);
  EXPECT_EQ(image.at(0, 2)[2], 255);  // bottom-left blue
  EXPECT_EQ(image.at(1, 2)[0], 255);  // bottom-right white
}

TEST(ImageIo, PngRoundTripKeepsEveryByteAndLeavesNoTempFile) {
  for (int channels = 1; channels <= 4; ++channels) {
    Image image(7, 5, channels);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
      image.pixels[i] = static_cast<std::uint8_t>((i * 37 + 11) % 256);
    }
    const fs::path file = tempDir() / ("round_" + std::to_string(channels) + ".png");
    writePng(image, file);
    EXPECT_FALSE(fs::exists(fs::path(file.string() + ".tmp")));
    const Image back = readImage(file);
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.pixels, image.pixels) << "channels " << channels;
  }
}

TEST(ImageIo, MissingFileNamesThePath) {
  const fs::path file = tempDir() / "does_not_exist.png";
  const std::string msg = messageOf([&] { readImage(file); });
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(ImageIo, EmptyFileIsRefused) {
  const fs::path file = tempDir() / "empty.png";
  writeBytes(file, "");
  const std::string msg = messageOf([&] { readImage(file); });
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("empty file"), std::string::npos) << msg;
}

TEST(ImageIo, TextFileIsNotAnImage) {
  const fs::path file = tempDir() / "notes.png";
  writeBytes(file, "these are not pixels\n");
  const std::string msg = messageOf([&] { readImage(file); });
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("not an image"), std::string::npos) << msg;
}

TEST(ImageIo, TruncatedPngIsDamaged) {
  const fs::path file = tempDir() / "truncated.png";
  writeBytes(file, tinyPngBytes().substr(0, 50));  // header and half of the pixel data
  const std::string msg = messageOf([&] { readImage(file); });
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("damaged"), std::string::npos) << msg;
}

// A 64x48 RGB JPEG written by VTK: top half bright red, bottom half dark blue (VTK row 0 is the
// bottom row).
std::string jpegBytes() {
  vtkNew<vtkImageData> data;
  data->SetDimensions(64, 48, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* p = static_cast<unsigned char*>(data->GetScalarPointer());
  for (int yVtk = 0; yVtk < 48; ++yVtk) {
    for (int x = 0; x < 64; ++x, p += 3) {
      const bool top = yVtk >= 24;
      p[0] = top ? 230 : 10;
      p[1] = top ? 20 : 10;
      p[2] = top ? 20 : 120;
    }
  }
  vtkNew<vtkJPEGWriter> writer;
  writer->SetInputData(data);
  writer->WriteToMemoryOn();
  writer->SetQuality(95);
  writer->Write();
  auto* result = writer->GetResult();
  return std::string(reinterpret_cast<const char*>(result->GetVoidPointer(0)),
                     static_cast<std::size_t>(result->GetNumberOfTuples()));
}

TEST(ImageIo, ReadsJpegTopRowFirst) {
  const fs::path file = tempDir() / "halves.jpg";
  writeBytes(file, jpegBytes());
  const Image image = readImage(file);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 48);
  ASSERT_EQ(image.channels, 3);
  EXPECT_NEAR(image.at(32, 5)[0], 230, 8);   // top: red
  EXPECT_NEAR(image.at(32, 42)[2], 120, 8);  // bottom: blue
  EXPECT_NEAR(image.at(32, 42)[0], 10, 8);
}

TEST(ImageIo, TruncatedJpegIsDamaged) {
  const fs::path file = tempDir() / "truncated.jpg";
  const std::string bytes = jpegBytes();
  writeBytes(file, bytes.substr(0, bytes.size() / 2));
  const std::string msg = messageOf([&] { readImage(file); });
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("damaged"), std::string::npos) << msg;
}

// Files that libpng itself rejects after the chunk walk passed: VTK's PNG reader segfaulted on
// each of them (rc 139 after "libpng error: Invalid IHDR data" / "Not enough image data").
TEST(ImageIo, PngThatLibpngRejectsIsAnErrorNotACrash) {
  const std::string zeros = std::string(1000, '\0');
  const ReadOptions noLimit{std::uint64_t{1} << 40};
  struct Case {
    std::string name, bytes, reason;
  };
  const std::vector<Case> cases = {
      {"wide_1000001.png", pngFile(1000001, 10, 8, 2, zeros), "damaged PNG: Invalid IHDR data"},
      {"wide_2p31.png", pngFile(0x7FFFFFFFu, 10, 8, 2, zeros), "damaged PNG: Invalid IHDR data"},
      {"colour_type_5.png", pngFile(10, 10, 8, 5, zeros), "damaged PNG: Invalid IHDR data"},
      // Too short for its size, but not by more than deflate's 1032:1: libpng finds it.
      {"short_idat.png", pngFile(100, 20, 8, 2, zeros), "damaged PNG: Not enough image data"},
  };
  for (const Case& c : cases) {
    const fs::path file = tempDir() / c.name;
    writeBytes(file, c.bytes);
    EXPECT_EQ(messageOf([&] { readImage(file, noLimit); }),
              "image '" + file.string() + "': " + c.reason);
  }
}

// The 2000x2000 RGB with zlib.compress(b'\0' * 1000) as IDAT (12 MB of samples from 20
// bytes): refused from the chunk sizes before 12 MB are allocated.
TEST(ImageIo, IdatTooShortForTheDeclaredSizeIsRefusedBeforeDecoding) {
  const fs::path file = tempDir() / "short_2000.png";
  const std::string bytes = pngFile(2000, 2000, 8, 2, std::string(1000, '\0'));
  writeBytes(file, bytes);
  const std::uint32_t idat = (static_cast<unsigned char>(bytes[33]) << 24) |
                             (static_cast<unsigned char>(bytes[34]) << 16) |
                             (static_cast<unsigned char>(bytes[35]) << 8) |
                             static_cast<unsigned char>(bytes[36]);
  EXPECT_EQ(messageOf([&] { readImage(file); }),
            "image '" + file.string() + "': damaged PNG: " + std::to_string(idat) +
                " bytes of IDAT data cannot hold the 2000x2000 px the IHDR declares (at least "
                "12000000 bytes of samples; deflate expands at most 1032 times)");
}

TEST(ImageIo, PixelLimitIsCheckedBeforeAnythingIsAllocated) {
  const fs::path png = tempDir() / "huge.png";
  writeBytes(png, pngFile(100000, 100000, 8, 2, std::string(1000, '\0')));
  EXPECT_EQ(messageOf([&] { readImage(png); }),
            "image '" + png.string() + "': PNG of 100000x100000 px = 10000000000 pixels, over "
            "the limit of 268435456 pixels (2^28); if the picture is really that large, raise "
            "the limit with drumseg photo --max-pixels N");
  // A JPEG header (SOI, APP0, SOF0 of 60000x60000, EOI): the size is read from SOF0.
  const fs::path jpg = tempDir() / "huge.jpg";
  writeBytes(jpg, std::string("\xFF\xD8\xFF\xE0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01"
                              "\x00\x00\xFF\xC0\x00\x0B\x08\xEA\x60\xEA\x60\x01\x01\x11\x00"
                              "\xFF\xD9",
                              35));
  EXPECT_EQ(messageOf([&] { readImage(jpg); }),
            "image '" + jpg.string() + "': JPEG of 60000x60000 px = 3600000000 pixels, over the "
            "limit of 268435456 pixels (2^28); if the picture is really that large, raise the "
            "limit with drumseg photo --max-pixels N");
  // The limit is inclusive and can be lowered or raised.
  const fs::path tiny = tempDir() / "limit.png";
  writeBytes(tiny, tinyPngBytes());
  EXPECT_EQ(messageOf([&] { readImage(tiny, ReadOptions{5}); }),
            "image '" + tiny.string() + "': PNG of 2x3 px = 6 pixels, over the limit of 5 "
            "pixels; if the picture is really that large, raise the limit with drumseg photo "
            "--max-pixels N");
  EXPECT_EQ(readImage(tiny, ReadOptions{6}).width, 2);
  const fs::path jpeg = tempDir() / "limit.jpg";
  writeBytes(jpeg, jpegBytes());
  EXPECT_NE(messageOf([&] { readImage(jpeg, ReadOptions{64 * 48 - 1}); })
                .find("JPEG of 64x48 px = 3072 pixels, over the limit of 3071 pixels"),
            std::string::npos);
  EXPECT_EQ(readImage(jpeg, ReadOptions{64 * 48}).height, 48);
}

// 16-bit samples become (v * 255 + 32767) / 65535, no gamma applied; with alpha the colour is
// the file's (not premultiplied); palettes and tRNS expand to RGB(A).
TEST(ImageIo, SixteenBitPalettedAndGrayPngsKeepTheirSamples) {
  auto be16 = [](unsigned v) {
    return std::string{static_cast<char>(v >> 8), static_cast<char>(v & 0xFF)};
  };
  const unsigned rgb[6] = {0, 65535, 2570, 32768, 128, 40000};
  std::string raw(1, '\0');
  for (unsigned v : rgb) raw += be16(v);
  const fs::path rgb16 = tempDir() / "rgb16.png";
  writeBytes(rgb16, pngFile(2, 1, 16, 2, raw));
  Image image = readImage(rgb16);
  ASSERT_EQ(image.channels, 3);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(image.pixels[i], (rgb[i] * 255 + 32767) / 65535) << "sample " << i;
  }

  const fs::path ga16 = tempDir() / "ga16.png";  // gray 40000 at alpha 65535 and 32768
  writeBytes(ga16, pngFile(2, 1, 16, 4, std::string(1, '\0') + be16(40000) + be16(65535) +
                                            be16(40000) + be16(32768)));
  image = readImage(ga16);
  ASSERT_EQ(image.channels, 2);
  EXPECT_EQ(image.pixels[0], 156);  // (40000 * 255 + 32767) / 65535
  EXPECT_EQ(image.pixels[1], 255);
  EXPECT_NEAR(image.pixels[2], 156, 1);
  EXPECT_EQ(image.pixels[3], 128);

  // 2-colour palette with tRNS on entry 1, 1 bit per pixel: pixels 0, 1, 1, 0.
  const fs::path pal = tempDir() / "palette.png";
  writeBytes(pal, pngFile(4, 1, 1, 3, std::string("\0\x60", 2),
                          pngChunk("PLTE", std::string("\x0A\x14\x1E\xC8\x64\x32", 6)) +
                              pngChunk("tRNS", std::string("\xFF\x80", 2))));
  image = readImage(pal);
  ASSERT_EQ(image.channels, 4);
  EXPECT_EQ(image.at(0, 0)[0], 10);
  EXPECT_EQ(image.at(0, 0)[3], 255);
  EXPECT_EQ(image.at(1, 0)[0], 200);
  EXPECT_EQ(image.at(1, 0)[2], 50);
  EXPECT_EQ(image.at(1, 0)[3], 128);
  EXPECT_EQ(image.at(3, 0)[1], 20);

  const fs::path gray = tempDir() / "gray.png";  // 8-bit gray, 3x2, rows top first
  writeBytes(gray, pngFile(3, 2, 8, 0, std::string("\0\x01\x02\x03\0\xFA\xFB\xFC", 8)));
  image = readImage(gray);
  ASSERT_EQ(image.channels, 1);
  EXPECT_EQ(image.pixels, (std::vector<std::uint8_t>{1, 2, 3, 250, 251, 252}));
}

TEST(ImageIo, WritePngRefusesInconsistentImages) {
  const fs::path file = tempDir() / "bad.png";
  Image image(4, 4, 3);
  image.pixels.resize(10);
  EXPECT_NE(messageOf([&] { writePng(image, file); }).find("expected width*height*channels"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { writePng(Image(), file); }).find("channels"), std::string::npos);
  EXPECT_NE(messageOf([&] { writePng(Image(0, 3, 1), file); }).find("empty image"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { writePng(Image(2, 2, 1), tempDir() / "no_dir" / "x.png"); })
                .find("cannot write PNG"),
            std::string::npos);
}

}  // namespace
