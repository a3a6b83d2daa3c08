#include "tetrabot/io/files.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "tetrabot/io/error.h"

namespace tetrabot::io {

std::string ReadTextFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path.string() + ": cannot read: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path.string() + ": cannot read: " + std::strerror(errno));
  }
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

namespace {

// "PATH: cannot write: REASON" from errno, after removing the temporary file
[[noreturn]] void Fail(const std::filesystem::path& path, const std::filesystem::path& tmp, int fd,
                       int error) {
  if (fd >= 0) ::close(fd);
  if (!tmp.empty()) ::unlink(tmp.c_str());
  throw WriteError(path.string() + ": cannot write: " + std::strerror(error));
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  const std::filesystem::path dir =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw WriteError(path.string() + ": cannot write: directory " + dir.string() +
                     " does not exist");
  }
  // the temporary name carries the pid so that concurrent writers never share it
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) Fail(path, {}, -1, errno);
  // every byte written (a short write is continued; a full disk or a size
  // limit fails here with ENOSPC or EFBIG, the CLI ignoring SIGXFSZ), then
  // on the disk before the rename: the new name never points at a file a
  // crash could leave short
  const char* p = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail(path, tmp, fd, errno);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) Fail(path, tmp, fd, errno);
  if (::close(fd) != 0) Fail(path, tmp, -1, errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) Fail(path, tmp, -1, errno);
  // the rename itself on the disk (a directory that cannot be synced is no error)
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

namespace {

// whether `name` is BASE.tmp.PID for some BASE (any when `base` is empty)
bool IsTemporaryName(const std::string& name, const std::string& base) {
  const auto at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0 || at + 5 == name.size()) return false;
  if (!base.empty() && name.compare(0, at, base) != 0) return false;
  if (!base.empty() && at != base.size()) return false;
  return name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

}  // namespace

void RemoveTemporaryFiles(const std::filesystem::path& dir) {
  // exactly the names WriteFileAtomically gives: NAME.tmp.PID
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && IsTemporaryName(e.path().filename().string(), "")) {
      std::filesystem::remove(e.path());
    }
  }
}

void RemoveStagingDirectories(const std::filesystem::path& dir) {
  const std::filesystem::path parent =
      dir.has_parent_path() ? dir.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec)) return;
  const std::string base = dir.filename().string();
  for (const auto& e : std::filesystem::directory_iterator(parent)) {
    if (e.is_directory() && IsTemporaryName(e.path().filename().string(), base)) {
      std::filesystem::remove_all(e.path());
    }
  }
}

}  // namespace tetrabot::io
