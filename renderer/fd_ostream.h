// An OpenEXR output stream on a file descriptor already open: an AtomicOutput's temporary, which
// was created with O_EXCL | O_NOFOLLOW. Writing through that descriptor instead of reopening the
// temporary by name means a name swapped after its creation (a symlink planted in a folder other
// users can write to) is never followed: the bytes go to the file this process created.
// Buffered. OpenEXR writes the line-offset table from OutputFile's destructor, which swallows
// exceptions, so a failed write is also remembered and finish() reports it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <OpenEXR/ImfIO.h>

namespace sweep {

class FdOStream final : public Imf::OStream {
 public:
  // `name` is what OpenEXR's messages call the file (the user's output, not the temporary).
  FdOStream(int fd, const std::string& name);
  void write(const char c[], int n) override;
  uint64_t tellp() override { return start_ + buf_.size(); }
  void seekp(uint64_t pos) override;
  // Writes what is still buffered; throws std::runtime_error (the errno text) if any write failed.
  void finish();

 private:
  void flush();
  int fd_;
  uint64_t start_ = 0;     // file offset of buf_[0]
  std::vector<char> buf_;  // bytes not yet written, contiguous from start_
  int error_ = 0;          // errno of the first failed write
};

}  // namespace sweep
