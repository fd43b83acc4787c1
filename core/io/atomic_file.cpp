// Atomic replace (temp file, fsync, rename, fsync of the directory) and bounded whole-file reads.
#include "core/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

#include "core/util/error.h"

namespace furrow::io {

namespace fs = std::filesystem;

namespace {

// Closes the descriptor on every path out of write_file_atomic.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string errno_text() { return std::strerror(errno); }

// After the rename, the new directory entry is only durable once the directory itself is synced.
void fsync_directory(const fs::path& dir, const fs::path& shown) {
  Fd d{::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)};
  if (d.fd < 0) throw Error("saved " + shown.string() + " but cannot open its folder to flush it: " + errno_text());
  // EINVAL: the file system does not support syncing directories (nothing more can be done).
  if (::fsync(d.fd) != 0 && errno != EINVAL)
    throw Error("saved " + shown.string() + " but flushing its folder failed: " + errno_text());
}

}  // namespace

fs::path resolve_symlinks(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {  // 40: the kernel's own limit (MAXSYMLINKS)
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(p, ec);
    if (ec || !fs::is_symlink(st)) return p;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw Error("cannot follow the symlink " + p.string() + ": " + ec.message());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  throw Error("cannot write " + path.string() + ": too many levels of symlinks");
}

void write_file_atomic(const fs::path& path, std::string_view contents) {
  const fs::path target = resolve_symlinks(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);

  // Keep the permission bits of what is there; a new file gets 0666 minus the umask, as any editor.
  mode_t mode = 0666;
  bool keep_mode = false;
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error("cannot replace " + path.string() + ": it is a folder");
    mode = st.st_mode & 07777;
    keep_mode = true;
  }

  std::random_device rd;
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp" + std::to_string(rd()));
  Fd f{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode)};
  if (f.fd < 0) throw Error("cannot write " + path.string() + ": " + errno_text());
  auto fail = [&](const std::string& what) {
    const std::string reason = errno_text();
    ::close(f.fd);
    f.fd = -1;
    fs::remove(tmp, ec);
    throw Error(what + path.string() + ": " + reason);
  };
  // open() applied the umask; the target's mode is restored exactly.
  if (keep_mode && ::fchmod(f.fd, mode) != 0) fail("cannot set the permissions of ");
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(f.fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write ");
    }
    written += static_cast<size_t>(n);
  }
  // fsync so the rename never exposes a file whose data is still only in the page cache.
  if (::fsync(f.fd) != 0) fail("cannot write ");
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) {
    const std::string reason = errno_text();
    fs::remove(tmp, ec);
    throw Error("cannot write " + path.string() + ": " + reason);
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string reason = errno_text();
    fs::remove(tmp, ec);
    throw Error("cannot replace " + path.string() + ": " + reason);
  }
  fsync_directory(dir, path);
}

std::string read_file(const fs::path& path, std::uint64_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string() + ": " + std::strerror(errno));
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw Error("cannot read " + path.string() + ": it is a folder");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw Error("cannot read " + path.string() + ": it is " + std::to_string(size) + " bytes, more than the " +
                std::to_string(max_bytes) + " bytes such a file can reasonably hold");
  std::string out;
  // Read in chunks up to the limit: a pipe or /proc file reports no size, and may grow.
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    out.append(buf, static_cast<size_t>(in.gcount()));
    if (out.size() > max_bytes)
      throw Error("cannot read " + path.string() + ": more than the " + std::to_string(max_bytes) +
                  " bytes such a file can reasonably hold");
  }
  if (in.bad()) throw Error("cannot read " + path.string() + ": read error");
  return out;
}

}  // namespace furrow::io
