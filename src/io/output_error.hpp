#pragma once
// The one exception the writers throw: something could not be written, and which file it was.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace runout::io {

class OutputError : public std::runtime_error {
 public:
  OutputError(std::filesystem::path file, const std::string& message);
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

}  // namespace runout::io
