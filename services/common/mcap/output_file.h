#ifndef XHMAP_RECORD_OUTPUT_FILE_H_
#define XHMAP_RECORD_OUTPUT_FILE_H_

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace xhmap::mcap {

// A file that could not be created or written; the message names the path
// and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file written straight to the kernel (no user-space buffer): what Write
// returned from is in the file even if the process is killed right after.
class OutputFile {
 public:
  // Creates 'path' or truncates it. Throws OutputError.
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Writes all 'size' bytes at the end. Throws OutputError.
  void Write(const std::uint8_t* data, std::size_t size);
  // Closes the file, reporting a failure the close reveals. Throws OutputError.
  void Close();

  // Bytes written so far: the offset of the next byte.
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace xhmap::mcap

#endif  // XHMAP_RECORD_OUTPUT_FILE_H_
