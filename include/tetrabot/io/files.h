// Whole-file reads and atomic writes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace tetrabot::io {

// Reads a whole file; throws InputError ("PATH: cannot read: REASON") if it
// cannot be opened.
std::string ReadTextFile(const std::filesystem::path& path);

// Writes `contents` to a temporary file beside `path` and renames it over
// `path`, so a reader never sees a half-written file and a failure leaves any
// previous file untouched. Throws InputError if the directory is not writable.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace tetrabot::io
