#pragma once
// Atomic replacement of output files: every writer of runout goes through here, so that a run
// killed at any moment leaves either the previous version of a file or the new one, never a torn
// one (ARCHITECTURE.md, "Outputs").
//
// The content is written under a temporary name in the target's folder
// (".<name>.tmp.<pid>.<n>"), flushed to disk (fsync), and renamed over the target; rename(2)
// within one file system replaces the target atomically. The folder is then fsynced so that the
// rename itself survives a power cut. On any failure the temporary file is removed and the
// exception travels on.
#include <filesystem>
#include <functional>
#include <string_view>

namespace runout::io {

// Calls write(temporary) to produce the content under the temporary name, then moves it over
// target. Throws OutputError when the folder is missing, when write produced no file, or when
// fsync or rename fail; an exception thrown by write is rethrown unchanged after the temporary
// file has been removed. The target's folder must exist.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temporary)>& write);

// Replaces target with text (bytes written as they are, no newline translation).
void write_text_atomically(const std::filesystem::path& target, std::string_view text);

}  // namespace runout::io
