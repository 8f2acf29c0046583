#include "stickslip/core/input_text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fmt/format.h>

#include "stickslip/core/error.hpp"

namespace stickslip {

std::string one_line(std::string_view text) {
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7F)
          out += fmt::format("\\x{:02x}", c);
        else
          out += ch;
    }
  }
  return out;
}

namespace {

// What a path that is not a regular file is, for the message.
std::string file_kind(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISFIFO(st.st_mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every way out.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_text_file(const std::filesystem::path& file, std::string_view what,
                           std::size_t max_bytes) {
  const std::string name = file.string();
  const std::string shown = one_line(name);
  if (name.empty()) throw InputError(fmt::format("{} '': empty path (allowed: a TOML file)", what));
  // O_NONBLOCK: opening a FIFO with no writer returns at once (it is then refused below) instead
  // of waiting for one; on a regular file it changes nothing. The checks are on the descriptor
  // (fstat), so the path cannot change between the check and the read.
  Descriptor d;
  d.fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (d.fd < 0)
    throw InputError(fmt::format("{} {}: cannot be read ({})", what, shown,
                                 errno == ENOENT ? "no such file" : std::strerror(errno)));
  struct stat st {};
  if (::fstat(d.fd, &st) != 0)
    throw InputError(fmt::format("{} {}: cannot be read ({})", what, shown, std::strerror(errno)));
  if (!S_ISREG(st.st_mode))
    throw InputError(fmt::format("{} {}: is {}, not a file (allowed: a TOML file)", what, shown,
                                 file_kind(st)));
  std::string text;
  char buf[1 << 14];
  for (;;) {
    const ssize_t n = ::read(d.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(fmt::format("{} {}: cannot be read ({})", what, shown, std::strerror(errno)));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes)
      throw InputError(fmt::format("{} {}: larger than {} bytes (allowed: a TOML file of at most {} "
                                   "bytes)", what, shown, max_bytes, max_bytes));
  }
  return text;
}

}  // namespace stickslip
