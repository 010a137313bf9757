// Writing output files so that a reader never sees half of one: content goes to a temporary file
// in the same directory, which is renamed over the target only when complete.
#pragma once

#include <functional>
#include <string>

namespace omnilrf::experiments::io {

// Writes `content` to `path` atomically. Creates missing parent directories. Throws core::Error
// naming the path on failure; on failure the target is untouched and no temporary file remains.
void WriteFileAtomically(const std::string& path, const std::string& content);

// As above, for writers that need a file name (e.g. cv::imwrite): `write(temp_path)` must create
// the temporary file; it is then renamed to `path`. `write` returning false is a failure.
void WriteFileAtomicallyWith(const std::string& path,
                             const std::function<bool(const std::string& temp_path)>& write);

// Reads a whole file; throws core::DataError(path, 0, "cannot open ...") when it cannot.
std::string ReadFile(const std::string& path);

}  // namespace omnilrf::experiments::io
