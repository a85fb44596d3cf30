#include "io_util.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

namespace pmorph::io_internal {

std::string read_file(const std::string& path, const Progress_callback& callback) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) fail(path, "is a directory, not a file");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes;
  // Sized from the file system, not from anything written inside the file; grows if the file does.
  const auto size = static_cast<std::size_t>(std::max<off_t>(info.st_size, 0));
  // Reserved, then resized chunk by chunk: zero-filling (and faulting in) a large file's buffer at once took
  // tens of ms before the first poll.
  bytes.reserve(size);
  // Chunks of 4 MB: a few ms each from the page cache, ~40 ms from a 100 MB/s disk, between two polls.
  constexpr std::size_t chunk = std::size_t(4) << 20;
  std::size_t got = 0;
  while (got < size) {
    report_progress(callback, double(got) / double(size), path);
    bytes.resize(got + std::min(chunk, size - got));
    const std::size_t n = std::fread(bytes.data() + got, 1, bytes.size() - got, file.get());
    got += n;
    if (n == 0) break;
  }
  bytes.resize(got);
  char buffer[1 << 16];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get())) bytes.append(buffer, n);
  if (std::ferror(file.get())) fail(path, std::string("read error: ") + std::strerror(errno));
  return bytes;
}

std::string extension(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace pmorph::io_internal
