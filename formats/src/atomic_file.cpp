// Atomic replacement of output files: a reader sees either the old file or the complete
// new one, never a partial write, even when the process dies mid-way.
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace delone {

std::string temporary_path_beside(const std::string& path, const std::string& suffix) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + suffix;
}

void commit_temporary(const std::string& temporary, const std::string& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    fail(DELONE_ERROR_IO, "cannot write '" + path + "': " + reason);
  }
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = temporary_path_beside(path, "");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(DELONE_ERROR_IO, "cannot write '" + path + "': " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      std::remove(tmp.c_str());
      fail(DELONE_ERROR_IO, "cannot write '" + path + "': " + reason);
    }
    done += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    std::remove(tmp.c_str());
    fail(DELONE_ERROR_IO, "cannot write '" + path + "': " + std::strerror(errno));
  }
  commit_temporary(tmp, path);
}

} // namespace delone
