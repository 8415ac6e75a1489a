// Running out of memory while rendering is a clear error, not a signal. Mesa's llvmpipe
// allocates as it compiles shaders and rasterises, and under an address-space limit (ulimit -v)
// it crashes (SIGSEGV in OSMesaCreateContextAttribs or in a shader link) instead of failing;
// VTK throws std::bad_alloc. So: the address space the renderer needs is asked for before the
// context is made (requireAddressSpace), bad_alloc is named (outOfMemoryText), and a crash
// under such a limit is reported as what it most likely is (reportCrashesUnderMemoryLimit).
#pragma once

#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>

namespace drumseg::render {

class OutOfMemory : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Measured: `drumseg figures` of a small study grows by 583 MiB of address space from the
// context's creation to its peak (2 cores; llvmpipe's threads and JIT included).
constexpr std::size_t kRendererAddressSpace = std::size_t{576} << 20;

// Throws OutOfMemory, naming `what`, the bytes and the address-space limit, unless `bytes` of
// address space can be reserved now (reserved and released at once; nothing is touched).
void requireAddressSpace(std::size_t bytes, const std::string& what);

// "out of memory (std::bad_alloc) ..." for an allocation failure, else e.what().
std::string outOfMemoryText(const std::exception& e);

// The address-space limit in KiB, or 0 when unlimited.
unsigned long long addressSpaceLimitKiB();

// Under a finite address-space limit, SIGSEGV and SIGBUS print "<program>: crashed under the
// address-space limit (ulimit -v) of L KiB: most likely out of memory in the OpenGL renderer
// (Mesa); raise the limit (signal N)" and exit 1. Without a limit, signals keep their default
// action. OffscreenContext installs it: once a context exists, a crash is most likely Mesa's.
void reportCrashesUnderMemoryLimit();

}  // namespace drumseg::render
