#include "io/file.hpp"
#include "core/layers.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace needlesteer::io {

namespace fs = std::filesystem;

std::string read_input_file(const fs::path& file, std::string_view what, std::size_t max_bytes) {
  const std::string where = file.string();
  const std::string cannot = "cannot read the " + std::string(what);
  const std::string too_large = "the " + std::string(what) + " is larger than " + std::to_string(max_bytes >> 20) +
                                " MiB: not a " + std::string(what);
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (!ec && fs::is_directory(st)) throw InputError(where, cannot + ": is a directory");
  if (!ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_fifo(st))
    throw InputError(where, cannot + ": not a regular file (a device or socket)");
  if (!ec && fs::is_regular_file(st))
    if (const std::uintmax_t n = fs::file_size(file, ec); !ec && n > max_bytes) throw InputError(where, too_large);
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) throw InputError(where, cannot + ": " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    text.append(buf, n);
    if (text.size() > max_bytes) {  // a pipe, or a file that grew while being read
      std::fclose(f);
      throw InputError(where, too_large);
    }
    if (n < sizeof buf) break;
  }
  const bool failed = std::ferror(f);
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(where, cannot + ": " + std::strerror(err));
  return text;
}

void write_file_atomically(const fs::path& path, std::string_view bytes, const std::string& where) {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw InputError(where, "cannot create the directory: " + ec.message());
  }
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(where, std::string("cannot write: ") + std::strerror(errno));
  auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(where, std::string("cannot write: ") + std::strerror(err));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail(errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(where, std::string("cannot write: ") + std::strerror(err));
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw InputError(where, "cannot write: " + ec.message());
  }
}

}  // namespace needlesteer::io
