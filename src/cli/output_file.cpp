#include "output_file.hpp"

#include "exit_codes.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <iostream>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace exosim {

std::string OutputFile::describeError(int err) const {
  const std::string what = stdout_ ? std::string("standard output") : "'" + path_ + "'";
  return "cannot write " + what + ": " + std::strerror(err ? err : EIO);
}

bool OutputFile::open(const std::string& path, std::string* error) {
  abandon();
  failed_ = false;
  direct_ = false;
  errno_ = 0;
  path_ = path;
  target_.clear();
  if (path == "-") {
    stdout_ = true;
    file_ = stdout;
    return true;
  }
  stdout_ = false;
  std::string target = path;
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    // Replace the file the link points to, not the link.
    if (char* real = ::realpath(path.c_str(), nullptr)) {
      target = real;
      std::free(real);
    }
  }
  bool replaces = false;  // an existing regular file, whose permission bits are kept
  if (::stat(target.c_str(), &st) == 0) {
    replaces = S_ISREG(st.st_mode);
    if (S_ISDIR(st.st_mode)) {
      *error = describeError(EISDIR);
      return false;
    }
    if (!S_ISREG(st.st_mode)) {
      // A device, a FIFO, a socket (/dev/null, a named pipe): written to directly; a
      // temporary beside it (in /dev) and a rename would replace the device.
      file_ = std::fopen(target.c_str(), "wb");
      if (!file_) {
        *error = describeError(errno);
        return false;
      }
      direct_ = true;
      return true;
    }
  }
  target_ = target;
  const std::size_t slash = target.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : target.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? target : target.substr(slash + 1);
  if (base.empty()) {
    *error = describeError(EISDIR);
    return false;
  }
  std::string pattern = dir + "." + base + ".XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) {
    *error = describeError(errno);
    return false;
  }
  temp_ = buf.data();
  // mkstemp creates the file 0600; give it the mode of the file it replaces, or the mode
  // a plain creat() would give a new file.
  if (replaces) {
    ::fchmod(fd, st.st_mode & 0777);
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
  }
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp_.c_str());
    temp_.clear();
    *error = describeError(err);
    return false;
  }
  return true;
}

bool OutputFile::write(const char* data, std::size_t size) {
  if (failed_ || !file_) return false;
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) {
    failed_ = true;
    errno_ = errno;
  }
  return !failed_;
}

bool OutputFile::commit(std::string* error, bool replace) {
  if (!file_) {
    *error = describeError(EBADF);
    return false;
  }
  if (!failed_ && std::fflush(file_) != 0) {
    failed_ = true;
    errno_ = errno;
  }
  if (stdout_) {
    file_ = nullptr;
    if (failed_ || std::ferror(stdout)) {
      *error = describeError(errno_);
      return false;
    }
    return true;
  }
  if (direct_) {
    const int closed = std::fclose(file_);
    file_ = nullptr;
    if (!failed_ && closed != 0) {
      failed_ = true;
      errno_ = errno;
    }
    if (failed_) *error = describeError(errno_);
    return !failed_;
  }
  if (!failed_ && ::fsync(::fileno(file_)) != 0 && errno != EINVAL && errno != EROFS) {
    failed_ = true;
    errno_ = errno;
  }
  const int closed = std::fclose(file_);
  file_ = nullptr;
  if (!failed_ && closed != 0) {
    failed_ = true;
    errno_ = errno;
  }
  bool placed = false;
  if (!failed_ && !replace) {
    if (::link(temp_.c_str(), target_.c_str()) == 0) {
      ::unlink(temp_.c_str());
      placed = true;
    } else if (errno != EPERM && errno != ENOTSUP && errno != EOPNOTSUPP && errno != EXDEV) {
      failed_ = true;  // EEXIST among them
      errno_ = errno;
    }
  }
  if (!failed_ && !placed && std::rename(temp_.c_str(), target_.c_str()) != 0) {
    failed_ = true;
    errno_ = errno;
  }
  if (failed_) {
    ::unlink(temp_.c_str());
    temp_.clear();
    *error = describeError(errno_);
    return false;
  }
  temp_.clear();
  return true;
}

void OutputFile::abandon() {
  if (file_ && !stdout_) std::fclose(file_);
  file_ = nullptr;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
}

int writeStdout(const std::string& text) {
  std::cout << text << std::flush;
  if (std::cout) return kExitOk;
  std::cerr << "exosim: cannot write to standard output\n";
  return kExitIo;
}

}  // namespace exosim
