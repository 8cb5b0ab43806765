#include "output_file.hpp"

#include "exit_codes.hpp"
#include "signals.hpp"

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
  int fd;
  {
    BlockSignals hold;  // a signal between mkstemp and registerTemporary would leave the file
    fd = ::mkstemp(buf.data());
    if (fd < 0) {
      *error = describeError(errno);
      return false;
    }
    temp_ = buf.data();
    slot_ = registerTemporary(temp_);
  }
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
    forgetTemporary(slot_);
    slot_ = -1;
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
    forgetTemporary(slot_);
    slot_ = -1;
    *error = describeError(errno_);
    return false;
  }
  temp_.clear();
  forgetTemporary(slot_);
  slot_ = -1;
  return true;
}

void OutputFile::abandon() {
  if (file_ && !stdout_) std::fclose(file_);
  file_ = nullptr;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  forgetTemporary(slot_);
  slot_ = -1;
}

Spool::~Spool() {
  if (file_) std::fclose(file_);
}

bool Spool::open(const std::string& output_path, std::string* error) {
  std::string dir;
  if (output_path == "-") {
    const char* tmp = std::getenv("TMPDIR");
    dir = tmp && *tmp ? tmp : "/tmp";
  } else {
    const std::size_t slash = output_path.rfind('/');
    dir = slash == std::string::npos ? "." : output_path.substr(0, slash == 0 ? 1 : slash);
  }
  what_ = output_path == "-" ? std::string("standard output") : "'" + output_path + "'";
  std::string pattern = dir + "/.exosim-rows.XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  int fd;
  {
    BlockSignals hold;  // no signal between mkstemp and unlink: the file is never left behind
    fd = ::mkstemp(buf.data());
    if (fd < 0) {
      *error = "cannot write " + what_ + ": its scratch file in '" + dir + "': " + std::strerror(errno);
      return false;
    }
    ::unlink(buf.data());  // nothing to remove later, whatever ends exosim
  }
  file_ = ::fdopen(fd, "w+b");
  if (!file_) {
    *error = "cannot write " + what_ + ": its scratch file in '" + dir + "': " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  return true;
}

bool Spool::write(const std::string& s) {
  if (failed_ || !file_) return false;
  if (!s.empty() && std::fwrite(s.data(), 1, s.size(), file_) != s.size()) {
    failed_ = true;
    errno_ = errno;
  }
  return !failed_;
}

bool Spool::copyTo(OutputFile& out, std::string* error) {
  if (!file_) return false;
  if (!failed_ && (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0)) {
    failed_ = true;
    errno_ = errno;
  }
  std::vector<char> chunk(1 << 20);
  while (!failed_ && !out.failed()) {
    const std::size_t k = std::fread(chunk.data(), 1, chunk.size(), file_);
    if (k > 0) out.write(chunk.data(), k);
    if (k < chunk.size()) {
      if (std::ferror(file_)) {
        failed_ = true;
        errno_ = errno;
      }
      break;
    }
  }
  std::fclose(file_);
  file_ = nullptr;
  // The rows are the output's: a failure to keep them (a full disk, `ulimit -f`) is its.
  if (failed_) *error = "cannot write " + what_ + ": " + std::strerror(errno_ ? errno_ : EIO);
  return !failed_ && !out.failed();
}

int writeStdout(const std::string& text) {
  std::cout << text << std::flush;
  if (std::cout) return kExitOk;
  std::cerr << "exosim: cannot write to standard output\n";
  return kExitIo;
}

}  // namespace exosim
