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
// `path` (synced to the disk first), so a reader never sees a half-written
// file and a failure leaves any previous file untouched and no temporary file
// behind. Throws WriteError ("PATH: cannot write: REASON") if the directory
// is missing or not writable, or a write, sync or rename fails (a full disk:
// ENOSPC; a file size limit: EFBIG, where SIGXFSZ is ignored).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Removes the temporary files ("NAME.tmp.PID") that a process killed during
// WriteFileAtomically leaves behind in `dir` (not in its subdirectories).
void RemoveTemporaryFiles(const std::filesystem::path& dir);

// Removes the staging directories "DIR.tmp.PID" beside `dir` that a process
// killed while making `dir` whole left behind (optimise::StartRun).
void RemoveStagingDirectories(const std::filesystem::path& dir);

}  // namespace tetrabot::io
