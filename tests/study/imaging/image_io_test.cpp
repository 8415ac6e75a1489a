// render/image_io: row order against a PNG written independently of VTK, round trips, and the
// errors for missing, empty, non-image and damaged files.
#include "render/image_io.h"

#include <gtest/gtest.h>
#include <vtkImageData.h>
#include <vtkJPEGWriter.h>
#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>

#include <unistd.h>

#include <array>
#include <functional>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using drumseg::render::Image;
using drumseg::render::ImageError;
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
