// Outputs (text or bytes) written atomically: to `path.tmp`, synced, then renamed, so a reader (or a killed make)
// never sees half a file.
#pragma once

#include <filesystem>
#include <string>

namespace drumseg::study {

// Creates the parent folder. Throws std::runtime_error naming the path when writing fails.
void writeTextAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace drumseg::study
