#include "io/output_error.hpp"

namespace runout::io {

OutputError::OutputError(std::filesystem::path file, const std::string& message)
    : std::runtime_error(file.string() + ": " + message), file_(std::move(file)) {}

}  // namespace runout::io
