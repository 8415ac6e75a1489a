#include "study/make_text.h"

#include <cstdio>

#include "study/config.h"

namespace drumseg::study {

const char* const kSafePathCharacters = "A-Z a-z 0-9 . _ - + , @ /";

namespace {

const std::string_view kPunctuation = "._-+,@/";

std::string shown(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u > 0x20 && u < 0x7f) return std::string("'") + c + "'";
  char hex[16];
  std::snprintf(hex, sizeof hex, "\\x%02x", u);
  return std::string(u == ' ' ? "' ' (a space)" : hex);
}

}  // namespace

bool isSafePathCharacter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
         kPunctuation.find(c) != std::string_view::npos;
}

void requireSafePath(const std::string& what, const std::string& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (isSafePathCharacter(path[i])) continue;
    throw StudyError(what + " " + path + ": character " + shown(path[i]) + " (position " + std::to_string(i + 1) +
                     ") is not allowed; a folder that study.mk and the Slurm scripts name may hold only " +
                     kSafePathCharacters + " (make cannot quote spaces or $ : % = # in a target's name, and "
                     "the shell reads the others)");
  }
}

std::string makeComment(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    out += u < 0x20 || u == 0x7f || c == '\\' ? '?' : c;
  }
  return out;
}

std::string makeValue(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      throw StudyError("cannot write '" + makeComment(text) + "' into study.mk: it holds the control character " +
                       shown(c));
    out += c == '$' ? "$$" : std::string(1, c);
  }
  return out;
}

std::string makeFolderGuard() {
  // SELF with every allowed character removed: empty when it holds no other.
  std::string strip = "$(SELF)";
  auto remove = [&](const std::string& c) { strip = "$(subst " + c + ",," + strip + ")"; };
  for (char c = 'A'; c <= 'Z'; ++c) remove(std::string(1, c));
  for (char c = 'a'; c <= 'z'; ++c) remove(std::string(1, c));
  for (char c = '0'; c <= '9'; ++c) remove(std::string(1, c));
  for (char c : kPunctuation) remove(c == ',' ? "$(DRUMSEG_COMMA)" : std::string(1, c));
  return std::string("# A folder renamed or copied to a name make or the shell would read: stop before any\n"
                     "# recipe (drumseg plan refuses such a name; see study/make_text.h).\n"
                     "DRUMSEG_COMMA := ,\n"
                     "DRUMSEG_UNSAFE := ") + strip + "\n" +
         "ifneq ($(DRUMSEG_UNSAFE),)\n"
         "$(error study.mk: the folder $(D) holds characters make cannot quote ($(DRUMSEG_UNSAFE)); allowed: " +
         kSafePathCharacters + "; rename the folder)\n"
         "endif\n"
         "ifeq ($(wildcard $(SELF)),)\n"
         "$(error study.mk: cannot find itself at $(SELF): does the folder's name hold a space? Allowed: " +
         kSafePathCharacters + ")\n"
         "endif\n";
}

}  // namespace drumseg::study
