#include "formbench/lib/io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <streambuf>

#include "formbench/lib/error.h"
#include "formbench/lib/scratch_dir.h"

namespace formbench {
namespace {

std::atomic<unsigned long> temp_counter{0};

std::string parent_of(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

std::string errno_text(int err) { return std::strerror(err); }

// Refuses an existing target that is not a regular file; lstat, so a symlink is refused too.
void refuse_non_regular_target(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0) return;  // absent (or unreachable: open will say)
  if (S_ISREG(st.st_mode)) return;
  const char* kind = S_ISDIR(st.st_mode)                          ? "a directory"
                     : S_ISLNK(st.st_mode)                        ? "a symbolic link"
                     : S_ISFIFO(st.st_mode)                       ? "a FIFO"
                     : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device"
                     : S_ISSOCK(st.st_mode)                       ? "a socket"
                                                                  : "not a regular file";
  throw InputError(path + ": output exists and is " + kind +
                   "; refusing to replace it (give a regular file path)");
}

// A std::streambuf over a file descriptor: buffered ::write with EINTR retry. The first
// failed write is remembered (errno) and every later write is dropped.
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd) { setp(buf_.data(), buf_.data() + buf_.size()); }
  int error() const { return err_; }
  bool flush_all() { return drain() && err_ == 0; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* data = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && err_ == 0) {
      const ssize_t k = ::write(fd_, data, left);
      if (k < 0) {
        if (errno == EINTR) continue;  // a signal arrived (SIGINT handling): retry
        err_ = errno;
        break;
      }
      data += k;
      left -= static_cast<std::size_t>(k);
    }
    setp(buf_.data(), buf_.data() + buf_.size());
    return err_ == 0;
  }

  int fd_;
  int err_ = 0;
  std::array<char, 1 << 16> buf_;
};

// Opens a fresh temporary file beside path (O_EXCL: never an existing one).
int open_temp(const std::string& path, std::string& tmp) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    tmp = path + ".tmp." + std::to_string(::getpid()) + "." +
          std::to_string(temp_counter.fetch_add(1));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

}  // namespace

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  refuse_non_regular_target(path);
  std::string tmp;
  const int fd = open_temp(path, tmp);
  if (fd < 0) throw InputError(path + ": cannot write file (" + errno_text(errno) + ")");
  auto discard = [&] {
    ::close(fd);
    ::unlink(tmp.c_str());
  };
  FdBuf buf(fd);
  try {
    std::ostream os(&buf);
    write(os);
    os.flush();
  } catch (...) {
    discard();
    throw;
  }
  if (!buf.flush_all()) {
    const std::string why = errno_text(buf.error());
    discard();
    throw InputError(path + ": write failed (" + why + ")");
  }
  if (::fsync(fd) != 0) {
    const std::string why = errno_text(errno);
    discard();
    throw InputError(path + ": cannot flush file to disk (" + why + ")");
  }
  if (::close(fd) != 0) {
    const std::string why = errno_text(errno);
    ::unlink(tmp.c_str());
    throw InputError(path + ": cannot flush file to disk (" + why + ")");
  }
  // Checked again just before the rename: the target may have appeared meanwhile.
  try {
    refuse_non_regular_target(path);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text(errno);
    ::unlink(tmp.c_str());
    throw InputError(path + ": cannot move the finished file into place (" + why + ")");
  }
  // The rename is durable only once the directory entry is on disk.
  const int dfd = ::open(parent_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomic(const std::string& path, const std::string& text) {
  write_file_atomic(path, [&](std::ostream& os) { os.write(text.data(), text.size()); });
}

void check_output_path(const std::string& path) {
  if (path.empty()) throw InputError("an output path is empty");
  refuse_non_regular_target(path);
  const std::string dir = parent_of(path);
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0)
    throw InputError(path + ": cannot write file (directory " + dir + ": " + errno_text(errno) +
                     ")");
  if (!S_ISDIR(st.st_mode))
    throw InputError(path + ": cannot write file (" + dir + " is not a directory)");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(path + ": cannot write file (directory " + dir + ": " + errno_text(errno) +
                     ")");
}

std::string read_input_file(const std::string& path, std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO for reading must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(path + ": cannot open file (no such file)");
    throw InputError(path + ": cannot open file (" + errno_text(err) + ")");
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError(path + ": cannot read file (" + errno_text(err) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory, not a file");
    throw InputError(path + ": not a regular file (device, FIFO or socket); refusing to read it");
  }
  const std::string cap = std::to_string(max_bytes >> 20) + " MiB";
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(path + ": file too large (" + std::to_string(st.st_size) +
                     " bytes; the limit for input files is " + cap + ")");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  std::array<char, 1 << 16> chunk;
  for (;;) {
    const ssize_t k = ::read(fd, chunk.data(), chunk.size());
    if (k < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw InputError(path + ": cannot read file (" + errno_text(err) + ")");
    }
    if (k == 0) break;
    text.append(chunk.data(), static_cast<std::size_t>(k));
    if (text.size() > max_bytes) {  // the file grew while being read
      ::close(fd);
      throw InputError(path + ": file too large (the limit for input files is " + cap + ")");
    }
  }
  ::close(fd);
  return text;
}

ScratchDir::ScratchDir(const std::string& prefix) {
  std::string templ = "/tmp/" + prefix + "XXXXXX";
  if (::mkdtemp(templ.data())) path_ = templ;
}

ScratchDir::~ScratchDir() {
  if (path_.empty()) return;
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace formbench
