#include "render/memory_guard.h"

#include <signal.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <new>

namespace drumseg::render {

namespace {

std::string limitText() {
  const unsigned long long kib = addressSpaceLimitKiB();
  return kib == 0 ? std::string("no address-space limit") :
                    "the address-space limit (ulimit -v) of " + std::to_string(kib) + " KiB";
}

// Written before the signal comes: a handler may only write() what is ready.
char crashMessage[512];
std::size_t crashMessageBytes = 0;

void onCrash(int sig) {
  const char digit[2] = {static_cast<char>('0' + sig / 10), static_cast<char>('0' + sig % 10)};
  ssize_t ignored = ::write(2, crashMessage, crashMessageBytes);
  ignored = ::write(2, digit, 2);
  ignored = ::write(2, ")\n", 2);
  (void)ignored;
  ::_exit(1);
}

}  // namespace

unsigned long long addressSpaceLimitKiB() {
  struct rlimit r {};
  if (::getrlimit(RLIMIT_AS, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return 0;
  return static_cast<unsigned long long>(r.rlim_cur) / 1024;
}

void requireAddressSpace(std::size_t bytes, const std::string& what) {
  void* p = ::mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p != MAP_FAILED) {
    ::munmap(p, bytes);
    return;
  }
  throw OutOfMemory("out of memory: " + what + " needs about " + std::to_string(bytes >> 20) +
                    " MiB of address space more than is in use, and " + limitText() +
                    " leaves less: raise the limit");
}

std::string outOfMemoryText(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e) == nullptr) return e.what();
  return std::string("out of memory (") + e.what() + ") under " + limitText() +
         (addressSpaceLimitKiB() ? ": raise the limit" : "");
}

void reportCrashesUnderMemoryLimit() {
  if (addressSpaceLimitKiB() == 0) return;
  const std::string text = std::string(program_invocation_short_name) + ": crashed under " + limitText() +
                           ": most likely out of memory in the OpenGL renderer (Mesa); raise the limit (signal ";
  crashMessageBytes = std::min(text.size(), sizeof crashMessage);
  std::memcpy(crashMessage, text.data(), crashMessageBytes);
  struct sigaction sa {};
  sa.sa_handler = onCrash;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  ::sigaction(SIGSEGV, &sa, nullptr);
  ::sigaction(SIGBUS, &sa, nullptr);
}

}  // namespace drumseg::render
