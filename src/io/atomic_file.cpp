#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "io/output_error.hpp"

namespace runout::io {
namespace {

std::filesystem::path folder_of(const std::filesystem::path& file) {
  const auto parent = file.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

// Unique within the process (the counter) and across processes (the pid), so that two writers
// of the same target never share a temporary file.
std::filesystem::path temporary_name_for(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  std::string name = ".";
  name.append(target.filename().string())
      .append(".tmp.")
      .append(std::to_string(::getpid()))
      .append(".")
      .append(std::to_string(counter.fetch_add(1)));
  return target.parent_path() / name;
}

// Flushes a file's (or a folder's) content and metadata to the device.
void sync_to_disk(const std::filesystem::path& path, const std::filesystem::path& reported, int flags) {
  const int descriptor = ::open(path.c_str(), flags | O_CLOEXEC);
  if (descriptor < 0) {
    throw OutputError(reported, "cannot open " + path.string() + " to sync it: " + std::strerror(errno));
  }
  const int status = ::fsync(descriptor);
  const int sync_errno = errno;
  ::close(descriptor);
  if (status != 0) {
    throw OutputError(reported, "fsync of " + path.string() + " failed: " + std::strerror(sync_errno));
  }
}

void remove_quietly(const std::filesystem::path& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temporary)>& write) {
  if (target.filename().empty()) {
    throw OutputError(target, "not a file name");
  }
  const auto folder = folder_of(target);
  std::error_code status;
  if (!std::filesystem::is_directory(folder, status)) {
    throw OutputError(target, "folder " + folder.string() + " does not exist");
  }
  const auto temporary = temporary_name_for(target);
  try {
    write(temporary);
    if (!std::filesystem::is_regular_file(temporary, status)) {
      throw OutputError(target, "the writer produced no file");
    }
    sync_to_disk(temporary, target, O_RDONLY);
    std::filesystem::rename(temporary, target, status);
    if (status) {
      throw OutputError(target, "cannot rename " + temporary.string() + " over it: " + status.message());
    }
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
  // The new content is in place; syncing the folder makes the rename durable. A failure here
  // does not undo the (already visible) replacement, so it is still reported.
  sync_to_disk(folder, target, O_RDONLY | O_DIRECTORY);
}

void write_text_atomically(const std::filesystem::path& target, std::string_view text) {
  write_file_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) {
      throw OutputError(target, "cannot create " + temporary.string());
    }
    stream.write(text.data(), static_cast<std::streamsize>(text.size()));
    stream.close();
    if (!stream) {
      throw OutputError(target, "writing " + temporary.string() + " failed");
    }
  });
}

}  // namespace runout::io
