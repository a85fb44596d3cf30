// write_point_cloud(): PLY (binary little-endian or ASCII) and XYZ/PWN, written to a temporary file that is
// flushed and renamed over the target so that an interrupted write never leaves a truncated file.
#include <pmorph/io/write_point_cloud.h>
#include <pmorph/version.h>

#include "io_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <memory>

namespace pmorph {

namespace {

[[noreturn]] void write_failed(const std::string& path, const std::string& what) {
  throw Input_error(path + ": cannot write: " + what);
}

/// Appends the shortest decimal form that reads back as the same double (<= 17 significant digits).
void append_number(std::string& out, double v) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, ec == std::errc() ? end : buffer);
}

void append_point(std::string& out, const Oriented_point_cloud& cloud, std::size_t i, bool normals) {
  const Vector3& p = cloud.points[i];
  append_number(out, p.x()); out += ' ';
  append_number(out, p.y()); out += ' ';
  append_number(out, p.z());
  if (normals) {
    const Vector3& n = cloud.normals[i];
    out += ' '; append_number(out, n.x());
    out += ' '; append_number(out, n.y());
    out += ' '; append_number(out, n.z());
  }
  out += '\n';
}

class Atomic_file {
 public:
  explicit Atomic_file(const std::string& path) : path_(path) {
    temp_ = path + ".tmp-XXXXXX";
    int fd = ::mkstemp(temp_.data());
    if (fd < 0) write_failed(path, std::string("cannot create a temporary file beside it: ") + std::strerror(errno));
    fd_ = fd;
  }
  ~Atomic_file() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temp_.c_str());
  }
  Atomic_file(const Atomic_file&) = delete;
  Atomic_file& operator=(const Atomic_file&) = delete;

  void write(const std::string& data) {
    const char* p = data.data();
    std::size_t left = data.size();
    while (left > 0) {
      ssize_t n = ::write(fd_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) write_failed(path_, std::strerror(errno));
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  void commit() {
    // Readable like any file the user creates (mkstemp makes it 0600).
    mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd_, 0666 & ~mask);
    if (::fsync(fd_) != 0) write_failed(path_, std::strerror(errno));
    int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) write_failed(path_, std::strerror(errno));
    if (::rename(temp_.c_str(), path_.c_str()) != 0) write_failed(path_, std::strerror(errno));
    committed_ = true;
  }

 private:
  std::string path_, temp_;
  int fd_ = -1;
  bool committed_ = false;
};

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

void append_le(std::string& out, double v) {
  char raw[8];
  std::memcpy(raw, &v, 8);
  if (!host_is_little_endian()) std::reverse(raw, raw + 8);
  out.append(raw, 8);
}

}  // namespace

bool is_writable_point_format(const std::string& path) {
  const std::string ext = io_internal::extension(path);
  return ext == ".ply" || ext == ".xyz" || ext == ".pwn";
}

void write_point_cloud(const std::string& path, const Oriented_point_cloud& cloud, const Write_options& options) {
  const std::string ext = io_internal::extension(path);
  if (!is_writable_point_format(path))
    throw Parameter_error("output path '" + path + "': unknown extension '" + ext + "' (expected .ply, .xyz or .pwn)");
  if (!cloud.normals.empty() && cloud.normals.size() != cloud.points.size())
    throw Parameter_error("write_point_cloud: " + std::to_string(cloud.normals.size()) + " normals for " +
                          std::to_string(cloud.points.size()) + " points");
  const bool normals = cloud.has_normals();
  if (ext == ".pwn" && !normals) throw Parameter_error("output path '" + path + "': .pwn needs normals");

  Atomic_file file(path);
  std::string buffer;
  constexpr std::size_t flush_at = 1 << 20;
  if (ext == ".ply") {
    buffer = std::string("ply\nformat ") + (options.ascii ? "ascii" : "binary_little_endian") + " 1.0\n" +
             "comment written by pmorph " + version() + "\nelement vertex " + std::to_string(cloud.size()) +
             "\nproperty double x\nproperty double y\nproperty double z\n";
    if (normals) buffer += "property double nx\nproperty double ny\nproperty double nz\n";
    buffer += "end_header\n";
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (options.ascii) {
        append_point(buffer, cloud, i, normals);
      } else {
        for (int c = 0; c < 3; ++c) append_le(buffer, cloud.points[i][c]);
        if (normals)
          for (int c = 0; c < 3; ++c) append_le(buffer, cloud.normals[i][c]);
      }
      if (buffer.size() >= flush_at) {
        file.write(buffer);
        buffer.clear();
      }
    }
  } else {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      append_point(buffer, cloud, i, normals);
      if (buffer.size() >= flush_at) {
        file.write(buffer);
        buffer.clear();
      }
    }
  }
  file.write(buffer);
  file.commit();
}

}  // namespace pmorph
