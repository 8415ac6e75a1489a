// `drumseg figures` under an address-space limit (ulimit -v) ends with rc 1 and a message that
// says it ran out of memory. Was: SIGSEGV in OSMesaCreateContextAttribs at 320000 KiB (rc 139),
// an uncaught std::bad_alloc from VTK at 370000-390000 KiB (rc 134), SIGSEGV at 800000 KiB.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <new>
#include <stdexcept>
#include <filesystem>
#include <string>

#include "render/memory_guard.h"
#include "test_util.h"

namespace drumseg::study {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;
using testing::readText;
using testing::writeText;

// Runs `command` under bash; its exit status, or 128 + the signal that ended it.
int shell(const std::string& command) {
  const int status = std::system(("bash -c '" + command + "'").c_str());
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  const int rc = WEXITSTATUS(status);
  return rc;
}

TEST(OutOfMemory, FiguresUnderAnAddressSpaceLimitEndWithAMessage) {
  ScratchDir d("oom");
  const std::string drumseg = (fs::path(DRUMSEG_BINARY_DIR) / "drumseg").string();
  const std::string study = d.file("tiny.yaml"), out = d.file("o");
  writeText(study, "study: tiny\ndrum: {radius_m: 0.008, length_m: 0.003, rpm: 30}\n"
                   "integration: {threads: 1, max_overlap_fraction: 0.5}\nfill: {seed: 3, max_settle_time_s: 0.3}\n"
                   "run: {revolutions: 0.3, frames_per_revolution: 20}\n");
  ASSERT_EQ(shell(drumseg + " plan " + study + " --out " + out + " --no-calibrate > /dev/null"), 0);
  ASSERT_EQ(shell("make -s -f " + out + "/study.mk runs analysis DRUMSEG=" + drumseg + " > " + out + "/make.log 2>&1"), 0)
      << readText(out + "/make.log");
  for (const char* limit_kib : {"320000", "380000", "800000"}) {
    const std::string log = d.file(std::string("figures_") + limit_kib + ".log");
    const int rc = shell(std::string("ulimit -v ") + limit_kib + "; " + drumseg + " figures " + study + " --out " + out +
                         " > " + log + " 2>&1");
    const std::string text = readText(log);
    EXPECT_EQ(rc, 1) << limit_kib << " KiB:\n" << text;
    EXPECT_NE(text.find("drumseg figures: out of memory: the OpenGL renderer (OSMesa) needs about 576 MiB of address "
                        "space more than is in use, and the address-space limit (ulimit -v) of " +
                        std::string(limit_kib) + " KiB leaves less: raise the limit"),
              std::string::npos)
        << limit_kib << " KiB:\n" << text;
  }
}

TEST(OutOfMemory, AllocationFailuresAreNamed) {
  EXPECT_EQ(render::outOfMemoryText(std::bad_alloc()).rfind("out of memory (std::bad_alloc) under ", 0), 0u);
  EXPECT_EQ(render::outOfMemoryText(std::runtime_error("other")), "other");
  try {
    render::requireAddressSpace(std::size_t{1} << 60, "a test");
    FAIL() << "an exbibyte of address space was reserved";
  } catch (const render::OutOfMemory& e) {
    EXPECT_EQ(std::string(e.what()).rfind("out of memory: a test needs about 1099511627776 MiB of address space", 0),
              0u)
        << e.what();
  }
}

}  // namespace
}  // namespace drumseg::study
