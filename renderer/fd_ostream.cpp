#include "renderer/fd_ostream.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace sweep {

// Enough that a header's hundreds of small attribute writes and a ZIP chunk cost one write(2).
constexpr size_t kBufferBytes = size_t(1) << 20;

FdOStream::FdOStream(int fd, const std::string& name) : Imf::OStream(name.c_str()), fd_(fd) { buf_.reserve(kBufferBytes); }

void FdOStream::write(const char c[], int n) {
  if (error_) throw std::runtime_error(std::strerror(error_));
  buf_.insert(buf_.end(), c, c + n);
  if (buf_.size() >= kBufferBytes) flush();
}

void FdOStream::seekp(uint64_t pos) {
  if (pos == tellp()) return;
  flush();
  start_ = pos;
}

void FdOStream::flush() {
  size_t done = 0;
  while (done < buf_.size() && !error_) {
    ssize_t n = ::pwrite(fd_, buf_.data() + done, buf_.size() - done, off_t(start_ + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) error_ = n < 0 ? errno : ENOSPC;
    else done += size_t(n);
  }
  start_ += buf_.size();
  buf_.clear();
  if (error_) throw std::runtime_error(std::strerror(error_));
}

void FdOStream::finish() {
  if (!error_) flush();
  if (error_) throw std::runtime_error(std::strerror(error_));
}

}  // namespace sweep
