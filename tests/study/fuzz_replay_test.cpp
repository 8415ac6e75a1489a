// Replays the fuzz corpora (tests/fuzz/corpus/<target>/, the seeds) and the regression corpora
// (tests/fuzz/regressions/<target>/, every crash input the fuzzers found) through the same entry
// functions as the libFuzzer targets (tests/fuzz/fuzz_entries.h), in the ordinary build: each
// file is accepted or refused with its reader's documented error, never a crash or another
// exception. The generated good seeds must be accepted, so that the fuzzers start deep.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_entries.h"
#include "tests/fuzz/fuzz_generated_text.h"

namespace drumseg::fuzz {
namespace {
namespace fs = std::filesystem;

using Entry = Outcome (*)(const std::uint8_t*, std::size_t);

const std::map<std::string, Entry>& entries() {
  static const std::map<std::string, Entry> e = {{"fuzz_yaml", studyYaml},   {"fuzz_png", image},
                                                 {"fuzz_jpeg", image},       {"fuzz_runh5", runH5},
                                                 {"fuzz_checkpoint", checkpoint},
                                                 {"fuzz_study_mk", studyMkText},
                                                 {"fuzz_photo_summary", photoSummaryCsv},
                                                 {"fuzz_journal", journal}};
  return e;
}

std::vector<std::uint8_t> bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> filesUnder(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename() != ".gitkeep") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const fs::path kFuzzDir = fs::path(DRUMSEG_SOURCE_DIR) / "tests" / "fuzz";

Outcome replay(const std::string& target, const fs::path& file) {
  const std::vector<std::uint8_t> bytes = bytesOf(file);
  return entries().at(target)(bytes.data(), bytes.size());
}

void replayAll(const std::string& set) {
  int files = 0;
  for (const auto& [target, entry] : entries())
    for (const fs::path& file : filesUnder(kFuzzDir / set / target)) {
      SCOPED_TRACE(file.string());
      ++files;
      EXPECT_NO_THROW(replay(target, file));
    }
  if (set == "corpus") {
    EXPECT_GE(files, 30) << "the seed corpora are missing";
  }
}

TEST(FuzzReplay, EveryCorpusFileIsAcceptedOrRefusedWithItsDocumentedError) { replayAll("corpus"); }

TEST(FuzzReplay, EveryRegressionInputIsAcceptedOrRefusedWithItsDocumentedError) { replayAll("regressions"); }

// The seeds the fuzzers start from are files the readers take: a seed that stopped matching its
// reader (a changed checkpoint layout, say) would leave the fuzzer at the first check.
TEST(FuzzReplay, GeneratedGoodSeedsAreAccepted) {
  const std::vector<std::pair<std::string, std::string>> good = {
      {"fuzz_checkpoint", "fresh.ckpt"},  {"fuzz_checkpoint", "stepped.ckpt"},
      {"fuzz_checkpoint", "history_kept.ckpt"}, {"fuzz_checkpoint", "settled.bed"},
      {"fuzz_runh5", "tiny_run.h5"},      {"fuzz_png", "rgb_8x6.png"},
      {"fuzz_png", "rgba_4x4.png"},       {"fuzz_png", "gray_8x6.png"},
      {"fuzz_png", "gray_alpha_5x3.png"}, {"fuzz_jpeg", "rgb_16x8.jpg"},
      {"fuzz_jpeg", "gray_8x8.jpg"},     {"fuzz_study_mk", "dollar_touch_out"},
      {"fuzz_study_mk", "newline_shell_study_file"}, {"fuzz_photo_summary", "comma_newline_formula"},
      {"fuzz_journal", "1_frame.journal"}, {"fuzz_journal", "3_frames.journal"}};
  for (const auto& [target, name] : good) {
    const Outcome o = replay(target, kFuzzDir / "corpus" / target / name);
    EXPECT_EQ(o.verdict, Verdict::Accepted) << target << "/" << name << ": " << o.message;
  }
}

TEST(FuzzReplay, CraftedBadSeedsAreRefusedWithMessages) {
  const Outcome truncated = replay("fuzz_runh5", kFuzzDir / "corpus" / "fuzz_runh5" / "bad_truncated.h5");
  EXPECT_EQ(truncated.verdict, Verdict::Rejected);
  EXPECT_NE(truncated.message.find("truncated: the file has 20892 bytes, its HDF5 superblock records 41784"),
            std::string::npos)
      << truncated.message;
  const Outcome magic = replay("fuzz_checkpoint", kFuzzDir / "corpus" / "fuzz_checkpoint" / "bad_magic.ckpt");
  EXPECT_EQ(magic.verdict, Verdict::Rejected);
  EXPECT_EQ(magic.message, "checkpoint: not a drumseg engine checkpoint");
  const Outcome cut = replay("fuzz_checkpoint", kFuzzDir / "corpus" / "fuzz_checkpoint" / "bad_truncated.ckpt");
  EXPECT_EQ(cut.message, "checkpoint: truncated");
  const Outcome control = replay("fuzz_study_mk", kFuzzDir / "corpus" / "fuzz_study_mk" / "control_in_command");
  EXPECT_EQ(control.verdict, Verdict::Rejected);
  EXPECT_NE(control.message.find("it holds the control character \\x01"), std::string::npos) << control.message;
}

// The issue's injection strings pass the generated-text entries' invariants (a writer that left
// a name raw would throw std::logic_error there: a finding, not a pass).
TEST(FuzzReplay, GeneratedTextEntriesTakeTheIssuesInjectionStrings) {
  const std::string newline = "n\n$(shell touch PWNED5).yaml";
  const Outcome o = studyMkText(reinterpret_cast<const std::uint8_t*>(newline.data()), newline.size());
  EXPECT_EQ(o.verdict, Verdict::Accepted);
  const std::string names = std::string("=1+1\0a,b\0c\nd", 14);
  EXPECT_EQ(photoSummaryCsv(reinterpret_cast<const std::uint8_t*>(names.data()), names.size()).verdict,
            Verdict::Accepted);
}

// The journal seeds are what the writer writes today (a changed record layout regenerates them:
// build-fuzz/fuzz/fuzz_make_seeds tests/fuzz/corpus), and a damaged copy is refused by frame.
TEST(FuzzReplay, JournalSeedsAreCurrentAndDamageIsNamed) {
  const fs::path dir = fs::path(scratchFile("journal_seeds"));
  fs::create_directories(dir);
  writeJournalSeeds(dir.string());
  for (const char* name : {"1_frame.journal", "3_frames.journal"})
    EXPECT_EQ(bytesOf(dir / name), bytesOf(kFuzzDir / "corpus" / "fuzz_journal" / name)) << name;
  const Outcome cut = replay("fuzz_journal", kFuzzDir / "corpus" / "fuzz_journal" / "bad_cut.journal");
  EXPECT_EQ(cut.verdict, Verdict::Rejected);
  EXPECT_NE(cut.message.find(": frame 2 of 3 is missing"), std::string::npos) << cut.message;
  const Outcome flipped = replay("fuzz_journal", kFuzzDir / "corpus" / "fuzz_journal" / "bad_bit_flipped.journal");
  EXPECT_EQ(flipped.verdict, Verdict::Rejected);
  EXPECT_NE(flipped.message.find(": frame 1 of 3 is damaged (its checksum does not match its bytes)"), std::string::npos)
      << flipped.message;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drumseg::fuzz
