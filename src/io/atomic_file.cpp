#include "io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace holdfast {

void WriteFileAtomically(const std::filesystem::path& file, const std::string& bytes) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("cannot write '" + file.string() + "': " + why);
  };
  fs::path tmp = file;
  tmp += ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  // POSIX calls rather than a stream: each failure keeps its errno (ENOSPC, EFBIG, EDQUOT, EIO)
  // for the message, and fsync makes the data durable before the rename publishes it.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    fail(std::strerror(errno));
  }
  auto abandon = [&](int error) {
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(std::strerror(error));
  };
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      abandon(n < 0 ? errno : EIO);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    abandon(errno);
  }
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    fail(std::strerror(error));
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    fail(ec.message());
  }
}

}  // namespace holdfast
